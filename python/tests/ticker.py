"""A second Python thread that records a time stamp about every millisecond, to see whether
it keeps running while the main thread is inside a long C++ call (the GIL released)."""
import threading
import time


class Ticker:
    def __init__(self, period=0.001):
        self.period = period
        self.ticks = []
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._run, daemon=True)

    def _run(self):
        while not self._stop.is_set():
            self.ticks.append(time.perf_counter())
            time.sleep(self.period)

    def __enter__(self):
        self._thread.start()
        return self

    def __exit__(self, *exc):
        self._stop.set()
        self._thread.join()

    def between(self, start, end):
        return sum(1 for t in self.ticks if start < t < end)


def tick_rates(call, idle_seconds):
    """Ticks per second of a second thread while idle (for `idle_seconds`) and during
    `call()`, and how long the call took."""
    with Ticker() as ticker:
        time.sleep(idle_seconds)
        idle = ticker.between(0, time.perf_counter()) / idle_seconds
        start = time.perf_counter()
        call()
        end = time.perf_counter()
    return idle, ticker.between(start, end) / (end - start), end - start
