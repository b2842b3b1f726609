#include "sensors/radar/huffman_deflate.hpp"

#include <zlib.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cstring>

namespace rtr::sensors {
namespace {

constexpr int kLiterals = 257;  // bytes 0..255 and end-of-block (256)
constexpr int kEndOfBlock = 256;
constexpr int kMaxBits = 15;       // deflate's longest literal/length code
constexpr int kMaxLengthBits = 7;  // ... and longest code-length code
constexpr int kDistanceCodes = 2;  // unused, but sent (two 1-bit codes, as zlib does)
// The order in which code-length code lengths are sent (RFC 1951 3.2.7).
constexpr std::array<int, 19> kLengthOrder = {16, 17, 18, 0, 8,  7, 9,  6, 10, 5,
                                              11, 4,  12, 3, 13, 2, 14, 1, 15};

// LSB-first bit packing into a buffer sized in advance with 8 bytes of slack (no bounds checks,
// no branches: every flush stores 8 bytes and advances by the whole bytes in them).
class BitWriter {
 public:
  explicit BitWriter(std::uint8_t* p) : p_(p) {}
  // Up to 3 codes of at most 15 bits may be added between flushes (7 + 45 bits < 64).
  void add(std::uint32_t bits, int count) {
    acc_ |= static_cast<std::uint64_t>(bits) << used_;
    used_ += count;
  }
  void flush() {
    if constexpr (std::endian::native == std::endian::little) {
      std::memcpy(p_, &acc_, 8);
    } else {
      for (int i = 0; i < 8; ++i) p_[i] = static_cast<std::uint8_t>(acc_ >> (8 * i));
    }
    const int bytes = used_ >> 3;
    p_ += bytes;
    acc_ >>= 8 * bytes;  // bytes <= 6
    used_ &= 7;
  }
  void put(std::uint32_t bits, int count) {
    add(bits, count);
    flush();
  }
  // Pads to a whole byte and returns the end of the written bytes.
  std::uint8_t* finish() {
    if (used_ > 0) put(0, 8 - used_);
    return p_;
  }

 private:
  std::uint8_t* p_;
  std::uint64_t acc_ = 0;
  int used_ = 0;
};

// Canonical codes (RFC 1951 3.2.2), bit-reversed for LSB-first packing.
std::vector<std::uint32_t> canonicalCodes(const std::vector<std::uint8_t>& lengths) {
  std::array<std::uint32_t, kMaxBits + 2> count{}, next{};
  for (const std::uint8_t l : lengths) ++count[l];
  count[0] = 0;
  std::uint32_t code = 0;
  for (int bits = 1; bits <= kMaxBits; ++bits) {
    code = (code + count[bits - 1]) << 1;
    next[bits] = code;
  }
  std::vector<std::uint32_t> codes(lengths.size(), 0);
  for (std::size_t s = 0; s < lengths.size(); ++s) {
    const int l = lengths[s];
    if (l == 0) continue;
    std::uint32_t c = next[l]++, r = 0;
    for (int i = 0; i < l; ++i, c >>= 1) r = (r << 1) | (c & 1u);
    codes[s] = r;
  }
  return codes;
}

struct LengthToken {
  std::uint8_t symbol;  // 0..15 a length, 16 repeat previous, 17/18 runs of zeros
  std::uint8_t extra;   // value of the extra bits
};

// Run-length coding of the code lengths (RFC 1951 3.2.7).
std::vector<LengthToken> runLengths(const std::vector<std::uint8_t>& lengths) {
  std::vector<LengthToken> out;
  std::size_t i = 0;
  while (i < lengths.size()) {
    const std::uint8_t l = lengths[i];
    std::size_t run = 1;
    while (i + run < lengths.size() && lengths[i + run] == l) ++run;
    i += run;
    if (l == 0) {
      while (run >= 11) {
        const std::size_t r = std::min<std::size_t>(run, 138);
        out.push_back({18, static_cast<std::uint8_t>(r - 11)});
        run -= r;
      }
      if (run >= 3) {
        out.push_back({17, static_cast<std::uint8_t>(run - 3)});
        run = 0;
      }
      for (; run > 0; --run) out.push_back({0, 0});
    } else {
      out.push_back({l, 0});
      --run;
      while (run >= 3) {
        const std::size_t r = std::min<std::size_t>(run, 6);
        out.push_back({16, static_cast<std::uint8_t>(r - 3)});
        run -= r;
      }
      for (; run > 0; --run) out.push_back({l, 0});
    }
  }
  return out;
}

// One final or non-final dynamic-Huffman block of literals.
void writeBlock(const std::uint8_t* data, std::size_t n, bool final, BitWriter& bw) {
  std::vector<std::uint64_t> freq(kLiterals, 0);
  {
    // Four histograms: consecutive increments of one counter would serialise on memory.
    std::vector<std::uint32_t> h(4 * 256, 0);
    std::size_t i = 0;
    for (; i + 4 <= n; i += 4) {
      ++h[data[i]];
      ++h[256 + data[i + 1]];
      ++h[512 + data[i + 2]];
      ++h[768 + data[i + 3]];
    }
    for (; i < n; ++i) ++h[data[i]];
    for (int s = 0; s < 256; ++s) freq[s] = h[s] + h[256 + s] + h[512 + s] + h[768 + s];
  }
  freq[kEndOfBlock] = 1;
  const std::vector<std::uint8_t> lit_len = huffmanCodeLengths(freq, kMaxBits);
  const std::vector<std::uint32_t> lit_code = canonicalCodes(lit_len);

  std::vector<std::uint8_t> all(lit_len);
  all.insert(all.end(), kDistanceCodes, 1);
  const std::vector<LengthToken> tokens = runLengths(all);
  std::vector<std::uint64_t> cl_freq(19, 0);
  for (const LengthToken& t : tokens) ++cl_freq[t.symbol];
  const std::vector<std::uint8_t> cl_len = huffmanCodeLengths(cl_freq, kMaxLengthBits);
  const std::vector<std::uint32_t> cl_code = canonicalCodes(cl_len);
  int hclen = 19;
  while (hclen > 4 && cl_len[kLengthOrder[hclen - 1]] == 0) --hclen;

  bw.put(final ? 1u : 0u, 1);
  bw.put(2u, 2);  // dynamic Huffman codes
  bw.put(kLiterals - 257, 5);
  bw.put(kDistanceCodes - 1, 5);
  bw.put(static_cast<std::uint32_t>(hclen - 4), 4);
  for (int i = 0; i < hclen; ++i) bw.put(cl_len[kLengthOrder[i]], 3);
  for (const LengthToken& t : tokens) {
    bw.put(cl_code[t.symbol], cl_len[t.symbol]);
    if (t.symbol == 16) bw.put(t.extra, 2);
    if (t.symbol == 17) bw.put(t.extra, 3);
    if (t.symbol == 18) bw.put(t.extra, 7);
  }
  // Code and length in one word per byte value: one table load per byte.
  std::array<std::uint32_t, 256> table{};
  for (int s = 0; s < 256; ++s) table[s] = lit_code[s] | (std::uint32_t{lit_len[s]} << 16);
  std::size_t i = 0;
  for (; i + 3 <= n; i += 3) {
    const std::uint32_t e0 = table[data[i]], e1 = table[data[i + 1]], e2 = table[data[i + 2]];
    bw.add(e0 & 0xFFFFu, static_cast<int>(e0 >> 16));
    bw.add(e1 & 0xFFFFu, static_cast<int>(e1 >> 16));
    bw.add(e2 & 0xFFFFu, static_cast<int>(e2 >> 16));
    bw.flush();
  }
  for (; i < n; ++i) {
    const std::uint32_t e = table[data[i]];
    bw.put(e & 0xFFFFu, static_cast<int>(e >> 16));
  }
  bw.put(lit_code[kEndOfBlock], lit_len[kEndOfBlock]);
}

}  // namespace

std::vector<std::uint8_t> huffmanCodeLengths(const std::vector<std::uint64_t>& frequency,
                                             int max_bits) {
  std::vector<std::uint64_t> freq = frequency;
  std::vector<std::uint8_t> lengths(freq.size(), 0);
  for (;;) {
    std::vector<int> used;
    for (std::size_t s = 0; s < freq.size(); ++s) {
      if (freq[s] > 0) used.push_back(static_cast<int>(s));
    }
    if (used.empty()) return lengths;
    if (used.size() == 1) {
      lengths[used[0]] = 1;
      return lengths;
    }
    // Two-queue construction over the leaves sorted by (frequency, symbol): deterministic ties.
    std::sort(used.begin(), used.end(),
              [&](int a, int b) { return freq[a] != freq[b] ? freq[a] < freq[b] : a < b; });
    const std::size_t m = used.size();
    std::vector<std::uint64_t> weight(2 * m - 1);
    std::vector<std::size_t> parent(2 * m - 1, 0);
    for (std::size_t i = 0; i < m; ++i) weight[i] = freq[used[i]];
    std::size_t leaf = 0, inner = m, next = m;
    auto pick = [&] {
      if (leaf < m && (inner >= next || weight[leaf] <= weight[inner])) return leaf++;
      return inner++;
    };
    for (; next < 2 * m - 1; ++next) {
      const std::size_t a = pick(), b = pick();
      weight[next] = weight[a] + weight[b];
      parent[a] = parent[b] = next;
    }
    // Parents have larger indices: depths in one backward sweep.
    std::vector<int> depth(2 * m - 1, 0);
    int longest = 0;
    for (std::size_t v = 2 * m - 2; v-- > 0;) {
      depth[v] = depth[parent[v]] + 1;
      if (v < m) longest = std::max(longest, depth[v]);
    }
    if (longest <= max_bits) {
      for (std::size_t i = 0; i < m; ++i) lengths[used[i]] = static_cast<std::uint8_t>(depth[i]);
      return lengths;
    }
    for (std::uint64_t& f : freq) {
      if (f > 0) f = (f + 1) / 2;
    }
  }
}

void appendHuffmanOnlyZlib(const std::uint8_t* data, std::size_t n, std::vector<std::uint8_t>& out,
                           std::size_t block_bytes) {
  block_bytes = std::max<std::size_t>(block_bytes, 1);
  const std::size_t blocks = std::max<std::size_t>(1, (n + block_bytes - 1) / block_bytes);
  // Worst case: 15 bits per byte plus a header of at most ~300 bytes per block.
  const std::size_t start = out.size();
  out.resize(start + 2 + (n * kMaxBits) / 8 + 320 * blocks + 16);
  std::uint8_t* p = out.data() + start;
  p[0] = 0x78;  // deflate, 32 KiB window
  p[1] = 0x01;  // fastest compression level; (0x78 * 256 + 0x01) % 31 == 0
  BitWriter bw(p + 2);
  for (std::size_t b = 0; b < blocks; ++b) {
    const std::size_t a = b * block_bytes, len = std::min(block_bytes, n - std::min(n, a));
    writeBlock(data + a, len, b + 1 == blocks, bw);
  }
  std::uint8_t* end = bw.finish();
  uLong adler = ::adler32(0L, Z_NULL, 0);
  for (std::size_t a = 0; a < n; a += std::size_t{1} << 30) {
    adler = ::adler32(adler, data + a, static_cast<uInt>(std::min(n - a, std::size_t{1} << 30)));
  }
  for (int i = 0; i < 4; ++i) *end++ = static_cast<std::uint8_t>(adler >> (24 - 8 * i));
  out.resize(static_cast<std::size_t>(end - out.data()));
}

}  // namespace rtr::sensors
