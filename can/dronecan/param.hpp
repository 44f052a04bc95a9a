// The parameter services (DroneCAN spec, "Node configuration"), as a configuration tool calls
// them and as a node serves them:
//
//   uavcan.protocol.param.GetSet         service 11  0xA7B622F939D1A4D5  2..223 / 2..370 bytes
//     uint13 index, Value value, uint8[<=92] name (tail)
//     --- void5, Value value, void5, Value default_value, void6, NumericValue max_value,
//         void6, NumericValue min_value, uint8[<=92] name (tail)
//   uavcan.protocol.param.ExecuteOpcode  service 10  0x3B131AC5EB69D2CD  7 / 7 bytes
//     uint8 opcode (0 SAVE, 1 ERASE), int48 argument --- int48 argument, bool ok
//
// param.Value is a union with a 3-bit tag (5 fields): 0 empty, 1 int64 integer_value,
// 2 float32 real_value, 3 uint8 boolean_value, 4 uint8[<=128] string_value; param.NumericValue
// one with a 2-bit tag: 0 empty, 1 int64 integer_value, 2 float32 real_value. Both are nested
// in GetSet, so string_value always has its 8-bit length prefix; only GetSet's own last field,
// `name`, is tail-optimised. The void fields are zeros on the wire and ignored on reception;
// with them every Value starts on a byte boundary.
//
// Semantics: a request with a non-empty name addresses the parameter by name (index ignored),
// else by index (how a tool lists them); a non-empty value sets it. The response carries the
// value after the operation; an empty name in the response means "no such parameter".
// ExecuteOpcode SAVE stores the parameters in non-volatile memory, ERASE resets them to
// defaults (usually after a restart); argument is reserved (0).
//
// All functions are noexcept, allocation free and real-time safe, O(payload size).
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string_view>

#include "can/dronecan/dsdl.hpp"

namespace adrc::can::dronecan {
namespace param {

struct Value {
  enum class Tag : std::uint8_t { empty = 0, integer = 1, real = 2, boolean = 3, string = 4 };
  static constexpr unsigned kTagBits = 3;

  Tag tag = Tag::empty;
  std::int64_t integer_value = 0;
  float real_value = 0.0f;
  std::uint8_t boolean_value = 0;  // a uint8 on the wire; non-zero is true
  ByteString<128> string_value;

  static Value integer(std::int64_t v) noexcept;
  static Value real(float v) noexcept;
  static Value boolean(bool v) noexcept;
  // nullopt when longer than 128 bytes.
  static std::optional<Value> string(std::string_view v) noexcept;
};

struct NumericValue {
  enum class Tag : std::uint8_t { empty = 0, integer = 1, real = 2 };
  static constexpr unsigned kTagBits = 2;

  Tag tag = Tag::empty;
  std::int64_t integer_value = 0;
  float real_value = 0.0f;
};

// "empty", "integer", "real", "boolean", "string". Pure, RT-safe.
const char* to_string(Value::Tag tag) noexcept;

// Equal tags and equal selected fields (reals bitwise, so NaN equals the same NaN). Pure.
bool same(const Value& a, const Value& b) noexcept;
bool same(const NumericValue& a, const NumericValue& b) noexcept;

}  // namespace param

struct GetSet {
  static constexpr std::uint16_t kDataTypeId = 11;
  static constexpr std::uint64_t kSignature = 0xA7B622F939D1A4D5ULL;
  static constexpr std::string_view kName = "uavcan.protocol.param.GetSet";
  static constexpr std::uint16_t kMaxIndex = 8191;  // uint13
  static constexpr std::size_t kMaxName = 92;

  struct Request {
    static constexpr std::size_t kMaxPayload = 223;  // 1784 bits
    std::uint16_t index = 0;  // 0..8191 (encoders refuse more)
    param::Value value;       // empty: read; else write
    ByteString<kMaxName> name;
  };
  struct Response {
    static constexpr std::size_t kMaxPayload = 370;  // 2960 bits
    param::Value value;          // after the operation; empty: no such parameter
    param::Value default_value;  // optional (empty)
    param::NumericValue max_value;
    param::NumericValue min_value;
    ByteString<kMaxName> name;  // empty: no such parameter
  };
};

struct ExecuteOpcode {
  static constexpr std::uint16_t kDataTypeId = 10;
  static constexpr std::uint64_t kSignature = 0x3B131AC5EB69D2CDULL;
  static constexpr std::string_view kName = "uavcan.protocol.param.ExecuteOpcode";
  static constexpr std::uint8_t kOpcodeSave = 0;
  static constexpr std::uint8_t kOpcodeErase = 1;

  struct Request {
    static constexpr std::size_t kMaxPayload = 7;
    std::uint8_t opcode = kOpcodeSave;
    std::int64_t argument = 0;  // int48: clamped
  };
  struct Response {
    static constexpr std::size_t kMaxPayload = 7;  // 49 bits
    std::int64_t argument = 0;                     // int48: clamped
    bool ok = false;
  };
};

std::optional<std::size_t> encode(const GetSet::Request& msg, Payload& out) noexcept;
std::optional<std::size_t> encode(const GetSet::Response& msg, Payload& out) noexcept;
std::optional<std::size_t> encode(const ExecuteOpcode::Request& msg, Payload& out) noexcept;
std::optional<std::size_t> encode(const ExecuteOpcode::Response& msg, Payload& out) noexcept;

DecodeStatus decode(std::span<const std::uint8_t> payload, GetSet::Request& out) noexcept;
DecodeStatus decode(std::span<const std::uint8_t> payload, GetSet::Response& out) noexcept;
DecodeStatus decode(std::span<const std::uint8_t> payload, ExecuteOpcode::Request& out) noexcept;
DecodeStatus decode(std::span<const std::uint8_t> payload, ExecuteOpcode::Response& out) noexcept;

// A Value / NumericValue as a field of another type (never tail-optimised).
bool write_fields(BitWriter& w, const param::Value& v) noexcept;
DecodeStatus read_fields(BitReader& r, param::Value& v) noexcept;
bool write_fields(BitWriter& w, const param::NumericValue& v) noexcept;
DecodeStatus read_fields(BitReader& r, param::NumericValue& v) noexcept;

}  // namespace adrc::can::dronecan
