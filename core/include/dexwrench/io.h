// Output files: written to a temporary name and renamed, so an interrupted run
// never leaves a torn file.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace dexwrench {

// Writes `bytes` to `path` atomically (temporary file in the same folder, then rename).
void write_file_atomic(const std::string& path, const std::string& bytes);

// Writes several files as one: each goes to a temporary name first and all are renamed
// only once all are written, so a failure (a full disk) leaves none of them.
void write_files_atomic(const std::vector<std::pair<std::string, std::string>>& files);

// The bytes of a .npy file, for write_files_atomic.
std::string npy_bytes(const std::vector<float>& data, const std::vector<std::int64_t>& shape);
std::string npy_bytes(const std::vector<double>& data, const std::vector<std::int64_t>& shape);

// A NumPy .npy file (little-endian, C order) of float32 or float64 with `shape`.
void write_npy(const std::string& path, const std::vector<float>& data,
               const std::vector<std::int64_t>& shape);
void write_npy(const std::string& path, const std::vector<double>& data,
               const std::vector<std::int64_t>& shape);

// Reads a .npy file (versions 1-3, C order; little-endian float, signed or unsigned
// integers, bool) as doubles; `shape` receives its dimensions. Throws Error naming the
// file and what is wrong (missing, not .npy, Fortran order, unsupported dtype, truncated).
std::vector<double> read_npy(const std::string& path, std::vector<std::int64_t>* shape = nullptr);

// Creates a folder and its parents; throws Error naming it on failure.
void make_dirs(const std::string& path);

// Run folders are replaced whole, so only a folder that a run wrote (it holds this
// marker file) is ever replaced; anything else at that path is refused.
inline constexpr const char* kRunFolderMarker = ".dexwrench-run";

// Throws Error (prefixed by `where`) unless `dir` is absent, empty or a run folder: a
// plain file, a folder without the marker, the working folder or one above it is refused.
void check_run_folder_replaceable(const std::string& dir, const std::string& where);

// A new temporary folder beside `dir` (DIR.tmp-PID-N) holding the marker. Temporary
// folders beside it left by processes that died (killed, out of power) are removed.
std::string begin_run_folder(const std::string& dir, const std::string& where);

// Moves the finished temporary folder into place, replacing the run folder at `dir`
// (checked again first); the temporary folder is removed on failure.
void commit_run_folder(const std::string& temporary, const std::string& dir, const std::string& where);

// Deletes a folder and all it holds, ignoring errors (cleanup on a failure path).
void remove_quietly(const std::string& path);

// Bytes of memory this process may still use: the smaller of the system's available
// memory, the address-space limit (ulimit -v) and the cgroup's limit, less what it uses.
std::uint64_t memory_available();

// Throws Error unless `bytes` (an estimate of what `what` needs) fits in
// memory_available(); the message says how much is needed and how much there is.
void require_memory(double bytes, const std::string& what, const std::string& hint);

}  // namespace dexwrench
