#pragma once
// A zlib stream (RFC 1950) of deflate blocks (RFC 1951) that use Huffman coding of literals only,
// no string matching: the right tool for images of speckle (radar scans), whose filtered bytes
// have a skewed distribution but hardly any repeats worth finding. Each block of up to
// `block_bytes` input bytes gets its own dynamic code (length-limited to 15 bits). On a simulated
// 400 x 1723 scan (Sub-filtered): 1.0 ms and 388 kB, where zlib's own Huffman-only mode
// (Z_HUFFMAN_ONLY) takes 5-8 ms for 391 kB and OpenCV's PNG encoder (adaptive filters, zlib level
// 1) 15 ms for 421 kB (CPU times on this machine, loaded). One block per scan compresses best
// (the rows of a scan share their statistics). Any inflate decodes it.
#include <cstddef>
#include <cstdint>
#include <vector>

namespace rtr::sensors {

/// Appends the zlib stream of data[0, n) to `out`. Deterministic: the same input gives the same
/// bytes.
void appendHuffmanOnlyZlib(const std::uint8_t* data, std::size_t n, std::vector<std::uint8_t>& out,
                           std::size_t block_bytes = std::size_t{1} << 20);

/// Huffman code lengths of a symbol alphabet: 0 for symbols of frequency 0, otherwise at most
/// `max_bits` (frequencies are flattened, halving them, until the optimal code fits). With a
/// single used symbol its length is 1. Exposed for tests.
std::vector<std::uint8_t> huffmanCodeLengths(const std::vector<std::uint64_t>& frequency,
                                             int max_bits);

}  // namespace rtr::sensors
