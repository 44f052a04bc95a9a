// JSON form of the bench's messages: the fields under their DSDL names (DroneCAN) or DBC
// signal names (bench frames, can/adrc-hil.dbc), in declaration order.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "can/bench_frames.hpp"
#include "can/dronecan/messages.hpp"
#include "can/dronecan/param.hpp"
#include "can/dronecan/protocol_types.hpp"

namespace adrc::hil_can {

using Json = nlohmann::ordered_json;

// Adds the message's fields to `obj`.
void add_fields(Json& obj, const can::dronecan::Message& msg);
// Adds the fields of a node-type transfer (Allocation, LogMessage, the requests and responses of
// GetNodeInfo, RestartNode, param.GetSet, param.ExecuteOpcode); false when it is none of them
// or does not decode.
bool add_node_type_fields(Json& obj, const can::dronecan::RxTransfer& transfer);
// A param.Value / NumericValue as JSON (integer, number, bool, string; null when empty or not
// finite).
Json value_json(const can::dronecan::param::Value& v);
Json numeric_json(const can::dronecan::param::NumericValue& v);
// Adds the frame's DBC signals (and, for ImuAttitude, the rebuilt "q_WB") to `obj`.
void add_fields(Json& obj, const can::bench::Message& msg, const can::Frame& frame);

// One line of text: the "type" value, then key=value pairs of the other fields of a flat JSON
// object (arrays as [a,b,c]); "rx_timestamp_us" and "iface" are left to the caller.
std::string to_text(const Json& obj);

}  // namespace adrc::hil_can
