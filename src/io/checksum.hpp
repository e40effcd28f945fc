/// @file
/// @brief The checksums of checkpoint files (internal to the io module).
///
/// An array's checksum is the sum, modulo 2^64, of one 64-bit hash per row; a row's hash mixes
/// its global row index, the component count and its values taken as integers (a double by its
/// bits, an int32 zero-extended), one splitmix64 finalisation per value. A sum of row hashes
/// does not depend on how the rows are split among ranks: each rank adds up its own rows, one
/// MPI sum gives the whole, so a file written on 4 ranks is verified when read on 3. A flipped
/// bit, a row moved to another index, a missing or an extra row changes the sum (up to the
/// 2^-64 chance of a collision); values, not bytes, are hashed, so the sum is the same on any
/// byte order. Not cryptographic: it finds damage, not tampering.
#pragma once
#include <cstdint>
#include <cstring>
#include <string>

namespace tumbler::io::detail {

/// The splitmix64 finaliser (Steele, Lea & Flood 2014): a bijection of 64-bit words in
/// which every input bit changes about half of the output bits.
inline std::uint64_t mix64(std::uint64_t x)
{
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

inline std::uint64_t word_of(double v)
{
  std::uint64_t w;
  std::memcpy(&w, &v, sizeof w);
  return w;
}
inline std::uint64_t word_of(std::int64_t v) { return static_cast<std::uint64_t>(v); }
inline std::uint64_t word_of(std::int32_t v) { return static_cast<std::uint32_t>(v); }

/// Sum of the row hashes of @p rows rows of @p comps values, the first at global row @p first.
template <class T> std::uint64_t row_checksum(const T *data, std::uint64_t rows, std::uint64_t comps, std::uint64_t first)
{
  std::uint64_t sum = 0;
  for (std::uint64_t r = 0; r < rows; ++r) {
    std::uint64_t h = mix64((first + r) ^ (comps << 48));
    for (std::uint64_t c = 0; c < comps; ++c) h = mix64(h ^ word_of(data[r * comps + c]));
    sum += h;
  }
  return sum;
}

/// Hash of a byte string (the canonical text of a checkpoint's attributes).
inline std::uint64_t text_checksum(const std::string &s)
{
  std::uint64_t h = mix64(s.size());
  for (std::size_t k = 0; k < s.size(); k += 8) {
    std::uint64_t w = 0;
    for (std::size_t b = 0; b < 8 && k + b < s.size(); ++b) w |= static_cast<std::uint64_t>(static_cast<unsigned char>(s[k + b])) << (8 * b);
    h = mix64(h ^ w);
  }
  return h;
}

} // namespace tumbler::io::detail
