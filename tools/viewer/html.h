// Small helpers for writing self-contained HTML pages.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace dexwrench::viewer {

// Text safe inside an element or a quoted attribute (& < > " ').
std::string html_escape(std::string_view text);

// Standard base64 (RFC 4648, padded) of raw bytes.
std::string base64(const void* data, std::size_t size);
// Base64 of the little-endian bytes of a float32 array (what the page decodes into a Float32Array).
std::string base64_floats(const std::vector<float>& values);

// JSON text made safe inside <script type="application/json">: every "</" becomes "<\/"
// (a valid JSON escape), so no string can close the element.
std::string script_safe_json(std::string json);

// Formats a number for display with `digits` significant digits ("1.23e-05", "345.4").
std::string format_number(double value, int digits = 4);

}  // namespace dexwrench::viewer
