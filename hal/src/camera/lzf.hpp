// LZF decompression (the block format of Marc Lehmann's liblzf), used by PCD's
// binary_compressed data. Private to hal/camera.
//
// Real-time safety: no allocation; every read and write is bounds-checked.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

namespace cgrasp::hal::detail {

// Decompresses in into out. Returns the number of bytes written, or -1 when the input is
// corrupt (a back reference before the start, a run past the end of in or of out).
[[nodiscard]] std::ptrdiff_t lzf_decompress(std::span<const std::uint8_t> in, std::span<std::uint8_t> out) noexcept;

}  // namespace cgrasp::hal::detail
