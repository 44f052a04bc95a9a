#include "can/dronecan/param.hpp"

#include <bit>

namespace adrc::can::dronecan {
namespace param {

Value Value::integer(std::int64_t v) noexcept {
  Value x;
  x.tag = Tag::integer;
  x.integer_value = v;
  return x;
}

Value Value::real(float v) noexcept {
  Value x;
  x.tag = Tag::real;
  x.real_value = v;
  return x;
}

Value Value::boolean(bool v) noexcept {
  Value x;
  x.tag = Tag::boolean;
  x.boolean_value = v ? 1 : 0;
  return x;
}

std::optional<Value> Value::string(std::string_view v) noexcept {
  Value x;
  x.tag = Tag::string;
  if (!x.string_value.assign(v)) return std::nullopt;
  return x;
}

const char* to_string(Value::Tag tag) noexcept {
  switch (tag) {
    case Value::Tag::empty:
      return "empty";
    case Value::Tag::integer:
      return "integer";
    case Value::Tag::real:
      return "real";
    case Value::Tag::boolean:
      return "boolean";
    case Value::Tag::string:
      return "string";
  }
  return "unknown";
}

namespace {

// Tags 0..2 mean the same in both unions (empty, integer, real).
template <class V>
bool same_numeric(const V& a, const V& b) noexcept {
  switch (static_cast<std::uint8_t>(a.tag)) {
    case 1:
      return a.integer_value == b.integer_value;
    case 2:
      return std::bit_cast<std::uint32_t>(a.real_value) ==
             std::bit_cast<std::uint32_t>(b.real_value);
    default:
      return true;
  }
}

}  // namespace

bool same(const Value& a, const Value& b) noexcept {
  if (a.tag != b.tag) return false;
  if (a.tag == Value::Tag::boolean) return a.boolean_value == b.boolean_value;
  if (a.tag == Value::Tag::string) return a.string_value == b.string_value;
  return same_numeric(a, b);
}

bool same(const NumericValue& a, const NumericValue& b) noexcept {
  return a.tag == b.tag && same_numeric(a, b);
}

}  // namespace param

namespace {

constexpr unsigned kIndexBits = 13;
constexpr unsigned kArgumentBits = 48;

// The alternatives Value and NumericValue share, with the same tags: 0 empty, 1 int64,
// 2 float32. Writes / reads them; false for any other tag.
template <class V>
bool write_numeric(BitWriter& w, const V& v) noexcept {
  switch (static_cast<std::uint8_t>(v.tag)) {
    case 0:
      return true;
    case 1:
      w.write_signed(v.integer_value, 64);
      return true;
    case 2:
      w.write_float32(v.real_value);
      return true;
    default:
      return false;
  }
}

template <class V>
bool read_numeric(BitReader& r, V& v) noexcept {
  switch (static_cast<std::uint8_t>(v.tag)) {
    case 0:
      return true;
    case 1:
      v.integer_value = r.read_signed(64);
      return true;
    case 2:
      v.real_value = r.read_float32();
      return true;
    default:
      return false;
  }
}

// The union tag (tag_bits wide, at most max_tag): wrong_length past the end, bad_union_tag
// beyond the union's fields.
template <class V>
DecodeStatus read_tag(BitReader& r, V& v, unsigned tag_bits, std::uint8_t max_tag) noexcept {
  v = V{};
  const auto tag = static_cast<std::uint8_t>(r.read_unsigned(tag_bits));
  if (!r.ok()) return DecodeStatus::wrong_length;
  if (tag > max_tag) return DecodeStatus::bad_union_tag;
  v.tag = static_cast<typename V::Tag>(tag);
  return DecodeStatus::ok;
}

}  // namespace

bool write_fields(BitWriter& w, const param::Value& v) noexcept {
  using Tag = param::Value::Tag;
  w.write_unsigned(static_cast<std::uint8_t>(v.tag), param::Value::kTagBits);
  if (v.tag == Tag::boolean) {
    w.write_unsigned(v.boolean_value, 8);
  } else if (v.tag == Tag::string) {
    return write_array(w, v.string_value, false);
  } else if (!write_numeric(w, v)) {
    return false;  // a tag value outside the enum
  }
  return w.ok();
}

DecodeStatus read_fields(BitReader& r, param::Value& v) noexcept {
  using Tag = param::Value::Tag;
  const DecodeStatus s =
      read_tag(r, v, param::Value::kTagBits, static_cast<std::uint8_t>(Tag::string));
  if (s != DecodeStatus::ok) return s;
  if (v.tag == Tag::string) return read_array(r, v.string_value, false);
  if (v.tag == Tag::boolean) {
    v.boolean_value = static_cast<std::uint8_t>(r.read_unsigned(8));
  } else {
    (void)read_numeric(r, v);
  }
  return r.ok() ? DecodeStatus::ok : DecodeStatus::wrong_length;
}

bool write_fields(BitWriter& w, const param::NumericValue& v) noexcept {
  w.write_unsigned(static_cast<std::uint8_t>(v.tag), param::NumericValue::kTagBits);
  return write_numeric(w, v) && w.ok();
}

DecodeStatus read_fields(BitReader& r, param::NumericValue& v) noexcept {
  const DecodeStatus s = read_tag(r, v, param::NumericValue::kTagBits,
                                  static_cast<std::uint8_t>(param::NumericValue::Tag::real));
  if (s != DecodeStatus::ok) return s;
  (void)read_numeric(r, v);
  return r.ok() ? DecodeStatus::ok : DecodeStatus::wrong_length;
}

std::optional<std::size_t> encode(const GetSet::Request& msg, Payload& out) noexcept {
  if (msg.index > GetSet::kMaxIndex) return std::nullopt;
  BitWriter w(out);
  w.write_unsigned(msg.index, kIndexBits);
  if (!write_fields(w, msg.value)) return std::nullopt;
  if (!write_array(w, msg.name, true)) return std::nullopt;
  return w.byte_count();
}

std::optional<std::size_t> encode(const GetSet::Response& msg, Payload& out) noexcept {
  BitWriter w(out);
  w.write_unsigned(0, 5);  // void5
  if (!write_fields(w, msg.value)) return std::nullopt;
  w.write_unsigned(0, 5);  // void5
  if (!write_fields(w, msg.default_value)) return std::nullopt;
  w.write_unsigned(0, 6);  // void6
  if (!write_fields(w, msg.max_value)) return std::nullopt;
  w.write_unsigned(0, 6);  // void6
  if (!write_fields(w, msg.min_value)) return std::nullopt;
  if (!write_array(w, msg.name, true)) return std::nullopt;
  return w.byte_count();
}

std::optional<std::size_t> encode(const ExecuteOpcode::Request& msg, Payload& out) noexcept {
  BitWriter w(out);
  w.write_unsigned(msg.opcode, 8);
  w.write_signed(clamp_signed(msg.argument, kArgumentBits), kArgumentBits);
  return w.byte_count();
}

std::optional<std::size_t> encode(const ExecuteOpcode::Response& msg, Payload& out) noexcept {
  BitWriter w(out);
  w.write_signed(clamp_signed(msg.argument, kArgumentBits), kArgumentBits);
  w.write_bool(msg.ok);
  return w.byte_count();
}

DecodeStatus decode(std::span<const std::uint8_t> payload, GetSet::Request& out) noexcept {
  out = GetSet::Request{};
  BitReader r(payload);
  out.index = static_cast<std::uint16_t>(r.read_unsigned(kIndexBits));
  if (!r.ok()) return DecodeStatus::wrong_length;
  if (const DecodeStatus s = read_fields(r, out.value); s != DecodeStatus::ok) return s;
  return read_array(r, out.name, true);
}

DecodeStatus decode(std::span<const std::uint8_t> payload, GetSet::Response& out) noexcept {
  out = GetSet::Response{};
  BitReader r(payload);
  const auto step = [&r](unsigned void_bits, auto& field) {
    (void)r.read_unsigned(void_bits);  // void: ignored on reception
    if (!r.ok()) return DecodeStatus::wrong_length;
    return read_fields(r, field);
  };
  if (const DecodeStatus s = step(5, out.value); s != DecodeStatus::ok) return s;
  if (const DecodeStatus s = step(5, out.default_value); s != DecodeStatus::ok) return s;
  if (const DecodeStatus s = step(6, out.max_value); s != DecodeStatus::ok) return s;
  if (const DecodeStatus s = step(6, out.min_value); s != DecodeStatus::ok) return s;
  return read_array(r, out.name, true);
}

DecodeStatus decode(std::span<const std::uint8_t> payload, ExecuteOpcode::Request& out) noexcept {
  if (payload.size() != ExecuteOpcode::Request::kMaxPayload) return DecodeStatus::wrong_length;
  BitReader r(payload);
  out.opcode = static_cast<std::uint8_t>(r.read_unsigned(8));
  out.argument = r.read_signed(kArgumentBits);
  return DecodeStatus::ok;
}

DecodeStatus decode(std::span<const std::uint8_t> payload, ExecuteOpcode::Response& out) noexcept {
  if (payload.size() != ExecuteOpcode::Response::kMaxPayload) return DecodeStatus::wrong_length;
  BitReader r(payload);
  out.argument = r.read_signed(kArgumentBits);
  out.ok = r.read_bool();
  return DecodeStatus::ok;
}

}  // namespace adrc::can::dronecan
