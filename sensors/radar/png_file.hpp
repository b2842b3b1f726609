#pragma once
// Checked PNG file access for the radar formats: the file's chunk structure is verified (signature,
// chunk lengths, CRCs, IHDR, IEND) before OpenCV decodes it, so that a truncated, corrupt or
// non-PNG file gives an rtr::ConfigError naming the file and saying what is wrong, never a crash
// or a silently partial image. Writes go to a temporary file renamed into place, so an
// interrupted write never leaves a file that looks valid.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <opencv2/core.hpp>

namespace rtr::sensors {

/// Reads an 8-bit single-channel (grayscale) PNG. Throws ConfigError(path, message).
cv::Mat readGray8Png(const std::filesystem::path& path);

/// Encodes `image` as PNG (OpenCV, zlib level 1) and writes it atomically. Throws
/// ConfigError(path, message).
void writePngAtomically(const std::filesystem::path& path, const cv::Mat& image);

/// The PNG writer for radar scans (8-bit single-channel images of speckled noise): every row with
/// the Sub filter, then zlib deflate with Huffman coding only (Z_HUFFMAN_ONLY: speckle has no
/// repeats worth searching for). On a 400 x 1723 simulated Parking Loop scan: 4.8 ms of CPU for
/// the deflate against 8.6 ms for zlib level 1 with string matching, and the file 7% smaller
/// (390 kB against 419 kB); writePngAtomically (OpenCV) stays the general writer. Any PNG reader
/// decodes it. Throws ConfigError(path, message).
void writeNoisyGray8PngAtomically(const std::filesystem::path& path, const cv::Mat& image);
/// The same for a rows x width image given row by row: fill_row(r, out) writes row r's `width`
/// bytes to `out` (no image is assembled first).
void writeNoisyGray8PngAtomically(const std::filesystem::path& path, int rows, int width,
                                  const std::function<void(int, std::uint8_t*)>& fill_row);

}  // namespace rtr::sensors
