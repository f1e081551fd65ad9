#pragma once

#include "frontend/io/input_error.h"

#include <cstdint>
#include <cstring>
#include <string>
#include <type_traits>
#include <utility>

namespace stripeslam {

// Little-endian encoding of the saved result files (docs/formats.md),
// independent of the host's byte order.
class ByteWriter {
 public:
  template <typename T>
  void Put(T value) {
    static_assert(std::is_arithmetic_v<T>, "numbers only");
    using Bits = std::conditional_t<
        sizeof(T) == 1,
        uint8_t,
        std::conditional_t<
            sizeof(T) == 2,
            uint16_t,
            std::conditional_t<sizeof(T) == 4, uint32_t, uint64_t>>>;
    Bits bits;
    std::memcpy(&bits, &value, sizeof(T));
    for (size_t i = 0; i < sizeof(T); ++i) {
      bytes_.push_back(static_cast<char>((bits >> (8 * i)) & 0xff));
    }
  }
  void PutBytes(const std::string& raw) { bytes_ += raw; }
  void Reserve(size_t n) { bytes_.reserve(n); }
  const std::string& bytes() const { return bytes_; }

 private:
  std::string bytes_;
};

// Reads what ByteWriter wrote; a short or corrupt file throws InputError
// naming the file.
class ByteReader {
 public:
  ByteReader(const std::string& bytes, std::string file)
      : bytes_(bytes), file_(std::move(file)) {}

  template <typename T>
  T Get() {
    static_assert(std::is_arithmetic_v<T>, "numbers only");
    using Bits = std::conditional_t<
        sizeof(T) == 1,
        uint8_t,
        std::conditional_t<
            sizeof(T) == 2,
            uint16_t,
            std::conditional_t<sizeof(T) == 4, uint32_t, uint64_t>>>;
    Require(sizeof(T));
    Bits bits = 0;
    for (size_t i = 0; i < sizeof(T); ++i) {
      bits |= static_cast<Bits>(static_cast<uint8_t>(bytes_[position_ + i]))
              << (8 * i);
    }
    position_ += sizeof(T);
    T value;
    std::memcpy(&value, &bits, sizeof(T));
    return value;
  }
  std::string GetBytes(size_t n) {
    Require(n);
    std::string out = bytes_.substr(position_, n);
    position_ += n;
    return out;
  }
  // Throws unless `n` more bytes are there; call before trusting a count.
  void Require(size_t n) const {
    if (n > bytes_.size() - position_) {
      throw InputError(file_,
                       0,
                       "file is truncated or corrupt (wanted " +
                           std::to_string(n) + " bytes at offset " +
                           std::to_string(position_) +
                           "); re-run `stripeslam smooth` to rewrite it");
    }
  }
  bool AtEnd() const { return position_ == bytes_.size(); }
  size_t remaining() const { return bytes_.size() - position_; }
  const std::string& file() const { return file_; }

 private:
  const std::string& bytes_;
  std::string file_;
  size_t position_ = 0;
};

}  // namespace stripeslam
