#include "apps/hil-can/message_json.hpp"

#include <cmath>
#include <type_traits>
#include <variant>

namespace adrc::hil_can {
namespace {

namespace dc = can::dronecan;
namespace bench = can::bench;

void add_xyz(Json& obj, const char* prefix, const bench::Vec3& v) {
  static constexpr const char* kAxes[] = {"_x", "_y", "_z"};
  for (std::size_t i = 0; i < 3; ++i) obj[std::string(prefix) + kAxes[i]] = v[i];
}

void add_q(Json& obj, const bench::Quat& q) {
  for (std::size_t i = 0; i < 4; ++i) obj["q" + std::to_string(i)] = q[i];
}

}  // namespace

void add_fields(Json& obj, const dc::Message& msg) {
  std::visit(
      [&](const auto& m) {
        using T = std::decay_t<decltype(m)>;
        if constexpr (std::is_same_v<T, dc::RawCommand>) {
          obj["cmd"] = Json::array();
          for (std::size_t i = 0; i < m.count; ++i) obj["cmd"].push_back(m.cmd[i]);
        } else if constexpr (std::is_same_v<T, dc::EscStatus>) {
          obj["error_count"] = m.error_count;
          obj["voltage"] = m.voltage;
          obj["current"] = m.current;
          obj["temperature"] = m.temperature;
          obj["rpm"] = m.rpm;
          obj["power_rating_pct"] = m.power_rating_pct;
          obj["esc_index"] = m.esc_index;
        } else if constexpr (std::is_same_v<T, dc::NodeStatus>) {
          obj["uptime_sec"] = m.uptime_sec;
          obj["health"] = m.health;
          obj["mode"] = m.mode;
          obj["sub_mode"] = m.sub_mode;
          obj["vendor_specific_status_code"] = m.vendor_specific_status_code;
        } else if constexpr (std::is_same_v<T, dc::ArmingStatus>) {
          obj["status"] = m.status;
        }
      },
      msg);
}

void add_fields(Json& obj, const bench::Message& msg, const can::Frame& frame) {
  std::visit(
      [&](const auto& m) {
        using T = std::decay_t<decltype(m)>;
        if constexpr (std::is_same_v<T, bench::ImuRate>) {
          add_xyz(obj, "rate", m.w_WB_B_rad_s);
          obj["sample_counter"] = m.sample_counter;
          obj["valid"] = m.valid;
          obj["clipped"] = m.clipped;
        } else if constexpr (std::is_same_v<T, bench::ImuAttitude>) {
          const bench::SmallestThree s = bench::raw_smallest_three(frame);
          for (std::size_t i = 0; i < 3; ++i) {
            obj["q_small_" + std::to_string(i)] = s.raw[i] * bench::kQuatLsb;
          }
          obj["sample_counter"] = m.sample_counter;
          obj["valid"] = m.valid;
          obj["q_largest_index"] = s.largest_index;
          obj["q_WB"] = Json::array({m.q_WB[0], m.q_WB[1], m.q_WB[2], m.q_WB[3]});
        } else if constexpr (std::is_same_v<T, bench::ImuFd>) {
          obj["sample_counter"] = m.sample_counter;
          obj["timestamp_us"] = m.timestamp_us;
          add_xyz(obj, "rate", m.w_WB_B_rad_s);
          add_q(obj, m.q_WB);
          obj["valid"] = m.valid;
          obj["clipped"] = m.clipped;
        } else if constexpr (std::is_same_v<T, bench::TorqueCommand>) {
          add_xyz(obj, "torque", m.torque_B_Nm);
          obj["imu_counter"] = m.imu_counter;
          obj["armed"] = m.armed;
          obj["clipped"] = m.clipped;
        } else if constexpr (std::is_same_v<T, bench::TorqueCommandFd>) {
          obj["imu_counter"] = m.imu_counter;
          obj["timestamp_us"] = m.timestamp_us;
          add_xyz(obj, "torque", m.torque_B_Nm);
          obj["armed"] = m.armed;
          obj["clipped"] = m.clipped;
        }
      },
      msg);
}

Json value_json(const dc::param::Value& v) {
  using Tag = dc::param::Value::Tag;
  switch (v.tag) {
    case Tag::integer:
      return v.integer_value;
    case Tag::real:
      return std::isfinite(v.real_value) ? Json(v.real_value) : Json(nullptr);
    case Tag::boolean:
      return v.boolean_value != 0;
    case Tag::string:
      return std::string(v.string_value.str());
    case Tag::empty:
      break;
  }
  return nullptr;
}

Json numeric_json(const dc::param::NumericValue& n) {
  switch (n.tag) {
    case dc::param::NumericValue::Tag::integer:
      return n.integer_value;
    case dc::param::NumericValue::Tag::real:
      return std::isfinite(n.real_value) ? Json(n.real_value) : Json(nullptr);
    case dc::param::NumericValue::Tag::empty:
      break;
  }
  return nullptr;
}

namespace {

std::string hex(std::span<const std::uint8_t> bytes) {
  static constexpr char kHex[] = "0123456789abcdef";
  std::string s;
  for (std::uint8_t b : bytes) {
    s += kHex[b >> 4];
    s += kHex[b & 0xF];
  }
  return s;
}

template <class T>
bool decoded(const dc::RxTransfer& t, T& out) {
  return dc::decode(t.payload, out) == dc::DecodeStatus::ok;
}

bool add_service_fields(Json& obj, const dc::RxTransfer& t) {
  const bool req = t.kind == dc::TransferKind::service_request;
  switch (t.data_type_id) {
    case dc::GetNodeInfo::kDataTypeId: {
      if (req) {
        dc::GetNodeInfo::Request r;
        return decoded(t, r);
      }
      dc::GetNodeInfo::Response r;
      if (!decoded(t, r)) return false;
      obj["uptime_sec"] = r.status.uptime_sec;
      obj["health"] = r.status.health;
      obj["mode"] = r.status.mode;
      obj["vendor_specific_status_code"] = r.status.vendor_specific_status_code;
      obj["software_version"] = Json{{"major", r.software_version.major},
                                     {"minor", r.software_version.minor},
                                     {"optional_field_flags", r.software_version.optional_field_flags},
                                     {"vcs_commit", r.software_version.vcs_commit},
                                     {"image_crc", r.software_version.image_crc}};
      obj["hardware_version"] = Json{{"major", r.hardware_version.major},
                                     {"minor", r.hardware_version.minor},
                                     {"unique_id", hex(r.hardware_version.unique_id)}};
      obj["name"] = std::string(r.name.str());
      return true;
    }
    case dc::RestartNode::kDataTypeId: {
      if (req) {
        dc::RestartNode::Request r;
        if (!decoded(t, r)) return false;
        obj["magic_number"] = r.magic_number;
        return true;
      }
      dc::RestartNode::Response r;
      if (!decoded(t, r)) return false;
      obj["ok"] = r.ok;
      return true;
    }
    case dc::GetSet::kDataTypeId: {
      if (req) {
        dc::GetSet::Request r;
        if (!decoded(t, r)) return false;
        obj["index"] = r.index;
        obj["value"] = value_json(r.value);
        obj["value_type"] = dc::param::to_string(r.value.tag);
        obj["name"] = std::string(r.name.str());
        return true;
      }
      dc::GetSet::Response r;
      if (!decoded(t, r)) return false;
      obj["value"] = value_json(r.value);
      obj["value_type"] = dc::param::to_string(r.value.tag);
      obj["default_value"] = value_json(r.default_value);
      obj["max_value"] = numeric_json(r.max_value);
      obj["min_value"] = numeric_json(r.min_value);
      obj["name"] = std::string(r.name.str());
      return true;
    }
    case dc::ExecuteOpcode::kDataTypeId: {
      if (req) {
        dc::ExecuteOpcode::Request r;
        if (!decoded(t, r)) return false;
        obj["opcode"] = r.opcode;
        obj["argument"] = r.argument;
        return true;
      }
      dc::ExecuteOpcode::Response r;
      if (!decoded(t, r)) return false;
      obj["argument"] = r.argument;
      obj["ok"] = r.ok;
      return true;
    }
    default:
      return false;
  }
}

}  // namespace

bool add_node_type_fields(Json& obj, const dc::RxTransfer& t) {
  if (t.kind != dc::TransferKind::message) return add_service_fields(obj, t);
  if (t.data_type_id == dc::Allocation::kDataTypeId) {
    dc::Allocation a;
    if (!decoded(t, a)) return false;
    obj["node_id"] = a.node_id;
    obj["first_part_of_unique_id"] = a.first_part_of_unique_id;
    obj["unique_id"] = hex(a.unique_id.view());
    return true;
  }
  if (t.data_type_id == dc::LogMessage::kDataTypeId && !t.anonymous) {
    dc::LogMessage m;
    if (!decoded(t, m)) return false;
    obj["level"] = dc::log_level_name(m.level);
    obj["source"] = std::string(m.source.str());
    obj["text"] = std::string(m.text.str());
    return true;
  }
  return false;
}

std::string to_text(const Json& obj) {
  std::string s;
  if (obj.contains("type")) s = obj["type"].get<std::string>();
  for (const auto& [key, value] : obj.items()) {
    if (key == "type" || key == "rx_timestamp_us" || key == "iface") continue;
    if (!s.empty()) s += ' ';
    s += key;
    s += '=';
    s += value.is_string() ? value.get<std::string>() : value.dump();
  }
  return s;
}

}  // namespace adrc::hil_can
