// Filling and reading the fields of the generated C structs without overruns or leaks.
//
// Bounded strings are inline char arrays (string<32> is char[33]); set_string refuses what does
// not fit, set_text cuts a human sentence at a UTF-8 character boundary instead. Sequences are
// {_maximum, _length, _buffer, _release}; assign_sequence and resize_sequence free what the
// sequence held (when it owns it) and allocate with dds_alloc, so the Sample that holds the
// struct frees it with DDS_FREE_CONTENTS. The element types of armap.idl hold no heap memory of
// their own (their strings are bounded), which is what lets elements be copied as bytes.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <new>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>

#include <dds/dds.h>

namespace armap::daemon::dds {

// The text of a bounded string field, up to its NUL (or the whole array if a peer sent none).
template <std::size_t N>
std::string_view get_string(const char (&field)[N]) {
  return std::string_view(field, ::strnlen(field, N));
}

// Copies text into a bounded string field; throws std::length_error (naming `what`) when it
// does not fit, std::invalid_argument when it contains a NUL (the reader would see less).
template <std::size_t N>
void set_string(char (&field)[N], std::string_view text, std::string_view what) {
  if (text.find('\0') != std::string_view::npos) {
    throw std::invalid_argument(std::string(what) + " contains a NUL character");
  }
  if (text.size() > N - 1) {
    throw std::length_error(std::string(what) + " is " + std::to_string(text.size()) + " bytes, at most " +
                            std::to_string(N - 1) + " fit");
  }
  std::memcpy(field, text.data(), text.size());
  std::memset(field + text.size(), 0, N - text.size());
}

// The longest prefix of text of at most max bytes that ends on a UTF-8 character boundary.
std::string_view utf8_prefix(std::string_view text, std::size_t max);

// Copies a human sentence into a bounded string field, cut at a character boundary when it is
// too long (a reason is better shortened than not sent). NULs end it.
template <std::size_t N>
void set_text(char (&field)[N], std::string_view text) {
  text = text.substr(0, text.find('\0'));
  const std::string_view kept = utf8_prefix(text, N - 1);
  std::memcpy(field, kept.data(), kept.size());
  std::memset(field + kept.size(), 0, N - kept.size());
}

// The number an enum field holds, read without loading it as the enum: C++ gives an enum
// without a fixed underlying type only the values its enumerators need (0..3 for four), so a
// larger number from a newer peer would be undefined behaviour to load, not just unknown.
template <class E>
  requires std::is_enum_v<E>
std::uint32_t enum_value(const E& field) {
  static_assert(sizeof(E) == sizeof(std::uint32_t), "IDL enums are 32 bits on the wire and in C");
  std::uint32_t v = 0;
  std::memcpy(&v, &field, sizeof v);
  return v;
}

// Stores a number into an enum field, also one no enumerator has (tests; echoing a peer's value).
template <class E>
  requires std::is_enum_v<E>
void set_enum_value(E& field, std::uint32_t v) {
  static_assert(sizeof(E) == sizeof(std::uint32_t), "IDL enums are 32 bits on the wire and in C");
  std::memcpy(&field, &v, sizeof v);
}

template <class Seq>
using SequenceElement = std::remove_pointer_t<decltype(Seq::_buffer)>;

// The elements of a sequence field, as received or as filled.
template <class Seq>
std::span<const SequenceElement<Seq>> view_sequence(const Seq& seq) {
  if (seq._buffer == nullptr) return {};
  return {seq._buffer, seq._length};
}

// Makes seq hold `count` zeroed elements (of at most `bound`, the IDL's, else std::length_error)
// and returns them to be filled in place.
template <class Seq>
std::span<SequenceElement<Seq>> resize_sequence(Seq& seq, std::size_t count, std::size_t bound) {
  using E = SequenceElement<Seq>;
  static_assert(std::is_trivially_copyable_v<E>, "sequence elements are plain C structs");
  if (count > bound) {
    throw std::length_error("sequence of " + std::to_string(count) + " elements, the IDL allows " +
                            std::to_string(bound));
  }
  E* buffer = nullptr;
  if (count > 0) {
    buffer = static_cast<E*>(dds_alloc(count * sizeof(E)));
    if (buffer == nullptr) throw std::bad_alloc();
    std::memset(static_cast<void*>(buffer), 0, count * sizeof(E));
  }
  if (seq._release && seq._buffer != nullptr) dds_free(seq._buffer);
  seq._buffer = buffer;
  seq._length = static_cast<std::uint32_t>(count);
  seq._maximum = static_cast<std::uint32_t>(count);
  seq._release = true;
  return {buffer, count};
}

// Makes seq a copy of elements (at most `bound`).
template <class Seq>
void assign_sequence(Seq& seq, std::span<const SequenceElement<Seq>> elements, std::size_t bound) {
  const auto out = resize_sequence(seq, elements.size(), bound);
  if (!elements.empty()) std::memcpy(static_cast<void*>(out.data()), elements.data(), elements.size_bytes());
}

}  // namespace armap::daemon::dds
