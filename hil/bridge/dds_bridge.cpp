#include "hil/bridge/dds_bridge.hpp"

#include <pthread.h>
#include <sched.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "common/config_error.hpp"
#include "dds/clock.hpp"
#include "rt/clock.hpp"

namespace adrc::hil {

namespace {

template <class T, std::size_t N, class A>
void copy_to(T (&out)[N], const A& in) noexcept {
  for (std::size_t i = 0; i < N; ++i) out[i] = static_cast<T>(in[i]);
}

template <class T, std::size_t N, class S>
void copy_to_array(std::array<T, N>& out, const S (&in)[N]) noexcept {
  for (std::size_t i = 0; i < N; ++i) out[i] = static_cast<T>(in[i]);
}

constexpr std::chrono::milliseconds kWriterIdleWait{10};  // a lost doorbell costs at most this

}  // namespace

dds::Telemetry to_telemetry(const ControllerRecord& r, std::uint16_t vehicle_id,
                            std::uint64_t sample_seq) noexcept {
  dds::Telemetry t{};
  t.vehicle_id = vehicle_id;
  t.sample_seq = sample_seq;
  t.step_index = r.step_index;
  t.stamp_ns = r.rx_ns;
  t.t_s = r.t_s;
  copy_to(t.q_WB, r.q_WB);
  copy_to(t.q_WD, r.q_WD);
  copy_to(t.q_DB, r.q_DB);
  copy_to(t.w_WB_B_rad_s, r.w_WB_B);
  copy_to(t.w_d_D_rad_s, r.w_d_D);
  copy_to(t.w_e_B_rad_s, r.w_e_B);
  copy_to(t.w_e_hat_B_rad_s, r.w_e_hat_B);
  copy_to(t.xi_hat_B_Nm, r.xi_hat_B);
  copy_to(t.eta2_B_rad_s3, r.eta2_B);
  copy_to(t.torque_cmd_B_Nm, r.torque_cmd_B);
  copy_to(t.torque_applied_B_Nm, r.torque_applied_B);
  t.thrust_N = r.thrust_N;
  copy_to(t.motor_thrust_N, r.motor_thrust_N);
  copy_to(t.motor_u, r.motor_u);
  copy_to(t.esc_raw, r.esc_raw_sent);
  t.timing.period_ns = static_cast<std::uint32_t>(std::max<std::int64_t>(r.period_ns, 0));
  t.timing.last_period_ns = static_cast<std::uint32_t>(std::max<std::int64_t>(r.last_period_ns, 0));
  t.timing.wake_latency_ns = static_cast<std::int32_t>(r.wake_latency_ns);
  t.timing.wake_latency_max_ns = static_cast<std::int32_t>(r.wake_latency_max_ns);
  t.timing.exec_ns = static_cast<std::uint32_t>(std::max<std::int64_t>(r.exec_ns, 0));
  t.timing.exec_max_ns = static_cast<std::uint32_t>(std::max<std::int64_t>(r.exec_max_ns, 0));
  t.timing.overruns = r.overruns;
  t.armed = r.armed;
  t.failsafe = static_cast<adrc_msg_FailsafeState>(r.failsafe);
  return t;
}

dds::PlantTruth to_truth(const PlantRecord& r, std::uint16_t vehicle_id, std::uint64_t sample_seq,
                         std::int64_t period_ns, RunMode mode) noexcept {
  dds::PlantTruth p{};
  p.vehicle_id = vehicle_id;
  p.sample_seq = sample_seq;
  p.step_index = r.step;
  p.stamp_ns = mode == RunMode::lockstep ? r.tick_ns : r.tick_ns - r.wake_latency_ns + period_ns;
  p.t_s = r.t_s;
  copy_to(p.q_WB, r.q_WB);
  copy_to(p.w_WB_B_rad_s, r.w_WB_B);
  copy_to(p.xi_B_Nm, r.xi_B);
  copy_to(p.torque_ext_B_Nm, r.torque_external_B);
  copy_to(p.torque_applied_B_Nm, r.torque_actuator_B);
  copy_to(p.motor_speed_rad_s, r.motor_speed_rad_s);
  return p;
}

ReferenceCommand to_command(const dds::AttitudeReference& ref,
                            const ReferenceCommand& base) noexcept {
  ReferenceCommand c;
  c.seq = ref.seq;
  c.gain_1_s = base.gain_1_s;
  switch (ref.mode) {
    case adrc_msg_REF_ATTITUDE:
      c.kind = static_cast<std::uint8_t>(control::ReferenceKind::attitude_target);
      copy_to_array(c.q_WT, ref.q_WD_target);
      c.rate_limit_rad_s = ref.slew_rate_rad_s;
      c.accel_limit_rad_s2 = ref.slew_accel_rad_s2;
      break;
    case adrc_msg_REF_RATE_PROFILE:
      c.kind = static_cast<std::uint8_t>(control::ReferenceKind::sinusoid);
      copy_to_array(c.amplitude_rad_s, ref.amplitude_rad_s);
      copy_to_array(c.omega_rad_s, ref.omega_rad_s);
      copy_to_array(c.phase_rad, ref.phase_rad);
      copy_to_array(c.offset_rad_s, ref.offset_rad_s);
      break;
    case adrc_msg_REF_HOLD:
    default:
      c.kind = static_cast<std::uint8_t>(control::ReferenceKind::hold);
      break;
  }
  return c;
}

adrc_msg_Health bench_health(const LoopStatus& s, std::uint64_t telemetry_dropped,
                             std::uint32_t references_rejected) noexcept {
  if (!s.running) return adrc_msg_HEALTH_STARTING;
  if (s.health >= 2) return adrc_msg_HEALTH_FAILED;
  if (s.health == 1 || telemetry_dropped > 0 || references_rejected > 0 || s.can_rx_dropped > 0)
    return adrc_msg_HEALTH_DEGRADED;
  return adrc_msg_HEALTH_OK;
}

dds::BusConfig DdsOptions::bus() const {
  dds::BusConfig c = dds::BusConfig::from_env();
  if (domain) c.domain_id = *domain;
  if (topic_prefix) c.topic_prefix = *topic_prefix;
  c.security = security;
  c.validate();
  return c;
}

void DdsOptions::validate() const {
  const dds::BusConfig c = bus();
  if (c.security) dds::check_security(*c.security, c.domain_id, c.topic_prefix, topic_use);
  require_range("DdsOptions", "--telemetry-decimation", std::int64_t{telemetry_decimation}, 1,
                1'000'000);
  if (!(status_rate_hz >= 3.0 && status_rate_hz <= 1000.0)) {
    throw ConfigError({"DdsOptions", "BenchStatus rate", -1, value_text(status_rate_hz),
                       "[3, 1000] (at least 3 per 1 s lease)", "Hz"});
  }
  if (queue_capacity < 16 || queue_capacity > (1u << 20) ||
      (queue_capacity & (queue_capacity - 1)) != 0) {
    throw ConfigError({"DdsOptions", "--telemetry-queue", -1,
                       value_text(static_cast<std::int64_t>(queue_capacity)),
                       "a power of two in [16, 1048576]", ""});
  }
  reference_limits.validate();  // names the field, its value and the range
}

template <class R>
DdsNode<R>::DdsNode(const Config& config, ReferenceMailbox* reference, const ReferenceCommand& base)
    : config_(config),
      bus_((config.options.validate(), config.options.bus())),
      writer_(bus_.writer<Sample>()),
      status_writer_(bus_.writer<dds::BenchStatus>()),
      wake_(bus_.participant()),
      waitset_(bus_.participant()),
      queue_(config.options.queue_capacity),
      gate_([&] {
        dds::ReferenceLimits l = config.options.reference_limits;
        l.vehicle_id = config.options.vehicle_id;
        return l;
      }()),
      reference_(reference),
      base_(base),
      wall_minus_monotonic_ns_(dds::wall_ns() - rt::monotonic_now_ns()) {
  waitset_.attach(wake_, 0);
  if (reference_ != nullptr) {
    reference_reader_.emplace(bus_.reader<dds::AttitudeReference>());
    reference_ready_.emplace(*reference_reader_);
    waitset_.attach(*reference_ready_, 1);
  }
  writer_thread_ = std::thread([this] { writer_body(); });
  status_thread_ = std::thread([this] { status_body(); });
}

template <class R>
DdsNode<R>::~DdsNode() {
  stop();
}

template <class R>
void DdsNode<R>::stop() {
  if (!writer_thread_.joinable() && !status_thread_.joinable()) return;
  stop_.store(true, std::memory_order_release);
  bell_.signal();
  (void)wake_.set(true);
  if (writer_thread_.joinable()) writer_thread_.join();
  if (status_thread_.joinable()) status_thread_.join();
}

template <class R>
void DdsNode<R>::writer_body() noexcept {
  if (config_.mode == RunMode::lockstep) {
    // Lockstep keeps both RT threads busy; telemetry then takes what CPU is left, after the CSV
    // drain (in User-Mode Linux it took the drain's share and the CSV lost records).
    const sched_param idle{};
    (void)pthread_setschedparam(pthread_self(), SCHED_IDLE, &idle);
  }
  R r;
  std::uint64_t seq = 0;
  std::int64_t first_ns = 0;
  for (;;) {
    const bool stopping = stop_.load(std::memory_order_acquire);
    while (queue_.try_pop(r)) {
      dds::Status st;
      if constexpr (std::is_same_v<R, ControllerRecord>) {
        const dds::Telemetry t = to_telemetry(r, config_.options.vehicle_id, seq);
        st = writer_.write(t, r.sent_ns + wall_minus_monotonic_ns_);  // source time: the RT push
      } else {
        const dds::PlantTruth p =
            to_truth(r, config_.options.vehicle_id, seq, config_.period_ns, config_.mode);
        st = writer_.write(p);
      }
      ++seq;
      (st.ok() ? counters_.written : counters_.write_errors)
          .fetch_add(1, std::memory_order_relaxed);
      if (config_.writer_hook) {
        const std::int64_t now = rt::monotonic_now_ns();
        if (first_ns == 0) first_ns = now;
        config_.writer_hook(now - first_ns);
      }
    }
    if (stopping) break;  // emptied after the stop request was seen
    bell_.prepare();
    bell_.wait(queue_.size_approx() == 0 ? kWriterIdleWait : std::chrono::milliseconds(0));
  }
}

template <class R>
void DdsNode<R>::take_references() noexcept {
  dds::SampleBuffer<dds::AttitudeReference, 8> buffer;
  for (;;) {
    const dds::TakeResult taken = reference_reader_->take(buffer);
    if (taken.count == 0) return;
    for (std::size_t i = 0; i < taken.count; ++i) {
      if (!buffer.valid(i)) continue;
      const dds::AttitudeReference& ref = buffer[i];
      const std::optional<dds::Rejection> rejected = gate_.check(ref);
      counters_.references_accepted.store(gate_.accepted(), std::memory_order_relaxed);
      counters_.references_rejected.store(gate_.rejected(), std::memory_order_relaxed);
      if (rejected) {  // counted; the last valid one stays in force
        counters_.last_reject_reason.store(static_cast<std::uint8_t>(rejected->reason),
                                           std::memory_order_relaxed);
        continue;
      }
      if (current_ && dds::same_request(ref, *current_)) continue;  // a repeat: no restart
      current_ = ref;
      reference_->write(to_command(ref, base_));
      counters_.references_forwarded.fetch_add(1, std::memory_order_relaxed);
    }
  }
}

template <class R>
void DdsNode<R>::publish_status() noexcept {
  const LoopStatus& s = loop_status_.read_ref();
  dds::BenchStatus st{};
  st.vehicle_id = config_.options.vehicle_id;
  st.node = DdsSampleOf<R>::kNode;
  st.seq = status_seq_++;
  st.stamp_ns = rt::monotonic_now_ns();
  st.uptime_s = static_cast<double>(st.stamp_ns - config_.start_ns) * 1e-9;
  st.armed = s.armed;
  st.failsafe = static_cast<adrc_msg_FailsafeState>(s.failsafe);
  st.steps = s.steps;
  st.overruns = s.overruns;
  st.can_rx_dropped = s.can_rx_dropped;
  st.can_rejected_frames = s.can_rejected_frames;
  st.telemetry_dropped = queue_.dropped();
  gate_.fill_status(st);
  st.health = bench_health(s, st.telemetry_dropped, st.references_rejected);
  const dds::Status rc = status_writer_.write(st);
  (rc.ok() ? counters_.status_written : counters_.status_errors)
      .fetch_add(1, std::memory_order_relaxed);
}

template <class R>
void DdsNode<R>::status_body() noexcept {
  const auto period = std::chrono::nanoseconds(
      static_cast<std::int64_t>(std::llround(1e9 / config_.options.status_rate_hz)));
  auto next = std::chrono::steady_clock::now();
  dds_attach_t tokens[2];
  while (!stop_.load(std::memory_order_acquire)) {
    const auto now = std::chrono::steady_clock::now();
    if (now >= next) {
      publish_status();
      next = std::max(next + period, now);
      continue;
    }
    const dds::WaitResult w = waitset_.wait(tokens, next - now);
    if (stop_.load(std::memory_order_acquire)) break;
    bool referenced = false;
    for (std::size_t i = 0; i < std::min<std::size_t>(w.triggered, 2); ++i)
      referenced = referenced || tokens[i] == 1;
    if (referenced) {
      const std::uint32_t before = gate_.accepted() + gate_.rejected();
      take_references();
      if (gate_.accepted() + gate_.rejected() != before) publish_status();  // tell at once
    }
  }
  publish_status();  // the final counters (stop() comes after the RT thread ended)
}

template <class R>
Json DdsNode<R>::summary() const {
  Json j;
  j["enabled"] = true;
  j["domain"] = bus_.config().domain_id;
  j["topic_prefix"] = bus_.config().topic_prefix;
  j["vehicle_id"] = config_.options.vehicle_id;
  j["telemetry_decimation"] = config_.options.telemetry_decimation;
  j["queue_capacity"] = queue_.capacity();
  j["samples_written"] = counters_.written.load();
  j["write_errors"] = counters_.write_errors.load();
  j["telemetry_dropped"] = queue_.dropped();
  j["status_written"] = counters_.status_written.load();
  j["status_errors"] = counters_.status_errors.load();
  if (reference_ != nullptr) {
    Json r;
    r["accepted"] = gate_.accepted();
    r["rejected"] = gate_.rejected();
    r["forwarded"] = counters_.references_forwarded.load();
    if (const auto& last = gate_.last_rejection()) {
      char text[96];
      dds::describe_rejection(*last, text);
      r["last_reject"] = std::string(text);
    }
    j["references"] = r;
  }
  return j;
}

template <class R>
std::string dds_line(const DdsNode<R>& node) {
  std::string s = ", DDS: " + std::to_string(node.counters().written.load()) + " " +
                  (std::is_same_v<R, ControllerRecord> ? "Telemetry" : "PlantTruth") +
                  " written, " + std::to_string(node.telemetry_dropped()) + " dropped";
  if constexpr (std::is_same_v<R, ControllerRecord>) {
    s += ", references " + std::to_string(node.gate().accepted()) + " accepted / " +
         std::to_string(node.gate().rejected()) + " rejected";
  }
  return s;
}

template <class R>
std::unique_ptr<DdsNode<R>> start_dds_node(const DdsOptions& options, std::int64_t period_ns,
                                           RunMode mode, ReferenceMailbox* reference,
                                           const ReferenceCommand& base,
                                           const std::function<void(std::int64_t)>& writer_hook) {
  if (!options.enabled) return nullptr;
  options.validate();  // a bad option is a usage error, not a DDS failure
  typename DdsNode<R>::Config cfg;
  cfg.options = options;
  cfg.period_ns = period_ns;
  cfg.mode = mode;
  cfg.writer_hook = writer_hook;
  cfg.start_ns = rt::monotonic_now_ns();
  try {
    return std::make_unique<DdsNode<R>>(cfg, reference, base);
  } catch (const std::exception& e) {
    throw std::runtime_error(std::string("DDS: ") + e.what() + " (" +
                             dds::describe_bus(options.bus()) + "); --no-dds runs without it");
  }
}

template <class R>
Json dds_summary(const DdsNode<R>* node) {
  return node != nullptr ? node->summary() : Json{{"enabled", false}};
}

template std::unique_ptr<DdsNode<ControllerRecord>> start_dds_node(
    const DdsOptions&, std::int64_t, RunMode, ReferenceMailbox*, const ReferenceCommand&,
    const std::function<void(std::int64_t)>&);
template std::unique_ptr<DdsNode<PlantRecord>> start_dds_node(
    const DdsOptions&, std::int64_t, RunMode, ReferenceMailbox*, const ReferenceCommand&,
    const std::function<void(std::int64_t)>&);
template Json dds_summary(const DdsNode<ControllerRecord>*);
template Json dds_summary(const DdsNode<PlantRecord>*);
template std::string dds_line(const DdsNode<ControllerRecord>&);
template std::string dds_line(const DdsNode<PlantRecord>&);
template class DdsNode<ControllerRecord>;
template class DdsNode<PlantRecord>;

}  // namespace adrc::hil
