// LZF compression and decompression (the liblzf stream format used by PCD binary_compressed).
//
// Stream format: a sequence of runs, each starting with a control byte `c`:
//   c < 32          literal run: the next c + 1 bytes are copied to the output;
//   c >= 32         back-reference: length code L = c >> 5 (1..7; 7 means "add the next byte"),
//                   offset = ((c & 31) << 8 | next byte) + 1 bytes back from the current output
//                   end; L + 2 bytes are copied (the source may overlap the bytes being written).
// So a match is 3..264 bytes long and reaches at most 8192 bytes back.
#include <algorithm>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>
#include <vector>

#include "rgbd_people/core/error.h"
#include "rgbd_people/io/pcd.h"

namespace rgbd_people {
namespace {

constexpr std::size_t kMaxLiteral = 32;
constexpr std::size_t kMaxOffset = 1u << 13;          // 8192
constexpr std::size_t kMaxMatch = 7 + 255 + 2;        // 264
constexpr unsigned kHashBits = 14;

inline std::uint32_t hash3(const unsigned char* p) {
  const std::uint32_t v = (std::uint32_t(p[0]) << 16) | (std::uint32_t(p[1]) << 8) | p[2];
  return (v * 2654435761u) >> (32 - kHashBits);
}

}  // namespace

std::string lzfCompress(std::string_view input) {
  const auto* in = reinterpret_cast<const unsigned char*>(input.data());
  const std::size_t n = input.size();
  std::string out;
  out.reserve(n + n / kMaxLiteral + 16);

  // Positions + 1 of the last occurrence of each 3-byte hash (0 = none).
  std::vector<std::uint32_t> table(std::size_t(1) << kHashBits, 0);
  std::size_t literal_start = 0;  // first byte of the pending literal run

  auto flush_literals = [&](std::size_t end) {
    // Emit the pending literals [literal_start, end) in runs of at most 32 bytes.
    while (literal_start < end) {
      const std::size_t run = std::min(kMaxLiteral, end - literal_start);
      out.push_back(static_cast<char>(run - 1));
      out.append(reinterpret_cast<const char*>(in + literal_start), run);
      literal_start += run;
    }
  };

  std::size_t ip = 0;
  while (ip + 2 < n) {
    const std::uint32_t h = hash3(in + ip);
    const std::uint32_t candidate = table[h];
    table[h] = static_cast<std::uint32_t>(ip + 1);
    if (candidate != 0) {
      const std::size_t ref = candidate - 1;
      const std::size_t distance = ip - ref;  // >= 1
      if (distance <= kMaxOffset && std::memcmp(in + ref, in + ip, 3) == 0) {
        const std::size_t max_len = std::min(kMaxMatch, n - ip);
        std::size_t len = 3;
        while (len < max_len && in[ref + len] == in[ip + len]) ++len;
        flush_literals(ip);
        const std::size_t off = distance - 1;  // 0..8191
        const std::size_t code = len - 2;      // 1..262
        if (code < 7) {
          out.push_back(static_cast<char>((code << 5) | (off >> 8)));
        } else {
          out.push_back(static_cast<char>((7u << 5) | (off >> 8)));
          out.push_back(static_cast<char>(code - 7));
        }
        out.push_back(static_cast<char>(off & 0xff));
        // Index the positions inside the match so that later data can refer to them.
        const std::size_t end = ip + len;
        for (std::size_t p = ip + 1; p < end && p + 2 < n; ++p) table[hash3(in + p)] = static_cast<std::uint32_t>(p + 1);
        ip = end;
        literal_start = ip;
        continue;
      }
    }
    ++ip;
  }
  flush_literals(n);
  return out;
}

std::string lzfDecompress(std::string_view input, std::size_t expected_size, const std::string& source) {
  std::string out;
  lzfDecompressInto(input, expected_size, source, out);
  return out;
}

void lzfDecompressInto(std::string_view input, std::size_t expected_size, const std::string& source, std::string& out) {
  const auto* in = reinterpret_cast<const unsigned char*>(input.data());
  const std::size_t n = input.size();
  out.resize(expected_size);
  auto* op = reinterpret_cast<unsigned char*>(out.data());
  std::size_t ip = 0;
  std::size_t o = 0;
  const std::string what = "LZF data corrupt: ";
  while (ip < n) {
    const unsigned ctrl = in[ip++];
    if (ctrl < 32) {
      const std::size_t run = ctrl + 1;
      if (run > n - ip) throw Error(source, what + "literal run of " + std::to_string(run) + " bytes past the end of the input");
      if (run > expected_size - o)
        throw Error(source, what + "decompresses to more than the " + std::to_string(expected_size) + " bytes announced");
      std::memcpy(op + o, in + ip, run);
      ip += run;
      o += run;
    } else {
      std::size_t len = ctrl >> 5;
      if (len == 7) {
        if (ip >= n) throw Error(source, what + "back-reference cut off at the end of the input");
        len += in[ip++];
      }
      if (ip >= n) throw Error(source, what + "back-reference cut off at the end of the input");
      const std::size_t distance = ((std::size_t(ctrl & 31) << 8) | in[ip++]) + 1;
      len += 2;
      if (distance > o)
        throw Error(source, what + "back-reference " + std::to_string(distance) + " bytes before the start of the output");
      if (len > expected_size - o)
        throw Error(source, what + "decompresses to more than the " + std::to_string(expected_size) + " bytes announced");
      const std::size_t ref = o - distance;
      if (distance >= len) {
        std::memcpy(op + o, op + ref, len);  // no overlap
      } else {
        // Overlapping: the output repeats with period `distance`. Copy from `ref` in chunks that
        // only read bytes already written and double in length (k stays a multiple of distance).
        for (std::size_t k = 0; k < len;) {
          const std::size_t chunk = std::min(k + distance, len - k);
          std::memcpy(op + o + k, op + ref, chunk);
          k += chunk;
        }
      }
      o += len;
    }
  }
  if (o != expected_size)
    throw Error(source, what + "decompresses to " + std::to_string(o) + " bytes but " + std::to_string(expected_size) +
                            " were announced");
}

}  // namespace rgbd_people
