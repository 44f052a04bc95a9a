// Move-only RAII wrappers over Cyclone DDS C entities: participant, topic, writer, reader,
// waitset, guard and read conditions.
//
// - Each wrapper owns one entity handle and deletes it (dds_delete) in its destructor; a
//   moved-from wrapper owns nothing. Deleting a participant deletes its children as well, so the
//   order of destruction does not matter for correctness.
// - Construction is set-up: it throws DdsError (dds/error.hpp) naming the call and the return
//   code text. Not RT-safe.
// - The data path (Writer::write, Reader::take, WaitSet::wait, GuardCondition::set) is noexcept
//   and returns a Status. Samples are the fixed-size C structs generated from dds/idl/*.idl, so
//   the application side allocates nothing there: write() serialises from the caller's struct,
//   take() deserialises into a preallocated SampleBuffer. Cyclone itself does allocate inside
//   these calls (a serialised sample per write and per received sample, from its own heap),
//   and takes internal locks: keep them out of a real-time thread (hand samples to a non-RT
//   publisher thread through a lock-free queue).
#pragma once

#include <dds/dds.h>

#include <array>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <utility>

#include "dds/error.hpp"
#include "dds/qos.hpp"

namespace adrc::dds {

// Customisation point: TopicTraits<T>::descriptor() returns the idlc topic descriptor of T.
// Specialised for the project's types in dds/topics.hpp.
template <class T>
struct TopicTraits;

class Entity {
 public:
  Entity() noexcept = default;
  ~Entity();
  Entity(Entity&& other) noexcept;
  Entity& operator=(Entity&& other) noexcept;
  Entity(const Entity&) = delete;
  Entity& operator=(const Entity&) = delete;

  dds_entity_t handle() const noexcept { return handle_; }
  explicit operator bool() const noexcept { return handle_ > 0; }
  // Deletes the entity now (and its children). RT: no.
  void reset() noexcept;

 protected:
  explicit Entity(dds_entity_t handle) noexcept : handle_(handle) {}

  dds_entity_t handle_ = 0;
};

class Participant : public Entity {
 public:
  // Joins DDS domain `domain_id` with the configuration of CYCLONEDDS_URI (if set), and the
  // participant QoS `qos` if given (e.g. DDS Security's properties, dds/security.hpp).
  explicit Participant(dds_domainid_t domain_id, const Qos* qos = nullptr);
  dds_domainid_t domain_id() const noexcept { return domain_id_; }

 private:
  dds_domainid_t domain_id_ = 0;
};

class TopicBase : public Entity {
 public:
  const std::string& name() const noexcept { return name_; }

 protected:
  TopicBase(const Participant& participant, const dds_topic_descriptor_t* descriptor,
            std::string name);

 private:
  std::string name_;
};

template <class T>
class Topic : public TopicBase {
 public:
  Topic(const Participant& participant, std::string name)
      : TopicBase(participant, TopicTraits<T>::descriptor(), std::move(name)) {}
};

struct MatchedCount {
  Status status;
  std::uint32_t count = 0;
};

class WriterBase : public Entity {
 public:
  // Reliable writers: waits until every matched reader acknowledged everything written. RT: no.
  Status wait_for_acks(std::chrono::nanoseconds timeout) noexcept;
  // Renews the liveliness lease without writing (MANUAL_BY_* liveliness). RT: no.
  Status assert_liveliness() noexcept;
  // Number of readers currently matched. RT: no.
  MatchedCount matched_readers() const noexcept;
  // Polls matched_readers() until >= n or the timeout. Returns whether it got there. RT: no.
  bool wait_for_readers(std::uint32_t n, std::chrono::nanoseconds timeout) const noexcept;
  const std::string& topic_name() const noexcept { return topic_name_; }

 protected:
  WriterBase(const Participant& participant, const TopicBase& topic, const Qos& qos);

 private:
  std::string topic_name_;
};

template <class T>
class Writer : public WriterBase {
 public:
  Writer(const Participant& participant, const Topic<T>& topic, const Qos& qos)
      : WriterBase(participant, topic, qos) {}

  // Publishes one sample, stamped with the current wall-clock time. noexcept, no allocation on
  // the application side; not RT-safe (Cyclone allocates and locks inside, see the top).
  Status write(const T& sample) noexcept { return {dds_write(handle_, &sample)}; }
  // Same, with an explicit source timestamp [ns since the epoch].
  Status write(const T& sample, dds_time_t source_timestamp) noexcept {
    return {dds_write_ts(handle_, &sample, source_timestamp)};
  }
};

// Preallocated storage for Reader::take: N samples, their sample infos and the pointer array
// that dds_take wants. Fixed address: neither copyable nor movable.
template <class T, std::size_t N>
class SampleBuffer {
 public:
  static_assert(N > 0 && N <= 65536, "SampleBuffer size out of range");
  SampleBuffer() noexcept {
    for (std::size_t i = 0; i < N; ++i) pointers_[i] = &samples_[i];
  }
  SampleBuffer(const SampleBuffer&) = delete;
  SampleBuffer& operator=(const SampleBuffer&) = delete;

  static constexpr std::size_t capacity() noexcept { return N; }
  const T& operator[](std::size_t i) const noexcept { return samples_[i]; }
  const dds_sample_info_t& info(std::size_t i) const noexcept { return infos_[i]; }
  // False for the "invalid" samples that only carry an instance state change.
  bool valid(std::size_t i) const noexcept { return infos_[i].valid_data; }

  void** pointers() noexcept { return pointers_.data(); }
  dds_sample_info_t* infos() noexcept { return infos_.data(); }

 private:
  std::array<T, N> samples_{};
  std::array<dds_sample_info_t, N> infos_{};
  std::array<void*, N> pointers_{};
};

struct TakeResult {
  Status status;
  std::size_t count = 0;  // samples taken (valid or not)
};

struct LivelinessStatus {
  Status status;
  dds_liveliness_changed_status_t value{};
};

class ReaderBase : public Entity {
 public:
  // Number of writers currently matched. RT: no.
  MatchedCount matched_writers() const noexcept;
  // Reads and resets the liveliness-changed status (alive / not-alive writer counts). RT: no.
  LivelinessStatus liveliness_changed() noexcept;
  // Selects the statuses that trigger the reader in a WaitSet (e.g.
  // DDS_DATA_AVAILABLE_STATUS | DDS_LIVELINESS_CHANGED_STATUS). Throws DdsError.
  void set_status_mask(std::uint32_t mask);
  const std::string& topic_name() const noexcept { return topic_name_; }

 protected:
  ReaderBase(const Participant& participant, const TopicBase& topic, const Qos& qos);

 private:
  std::string topic_name_;
};

template <class T>
class Reader : public ReaderBase {
 public:
  Reader(const Participant& participant, const Topic<T>& topic, const Qos& qos)
      : ReaderBase(participant, topic, qos) {}

  // Takes up to N samples into `buffer` (any instance, any state). noexcept, no allocation on
  // the application side (samples are fixed-size); not RT-safe (Cyclone locks inside).
  template <std::size_t N>
  TakeResult take(SampleBuffer<T, N>& buffer) noexcept {
    const dds_return_t rc =
        dds_take(handle_, buffer.pointers(), buffer.infos(), N, static_cast<std::uint32_t>(N));
    return {Status{rc}, rc > 0 ? static_cast<std::size_t>(rc) : 0u};
  }
};

// Triggers when the reader has samples in the given states (default: any).
class ReadCondition : public Entity {
 public:
  explicit ReadCondition(const ReaderBase& reader, std::uint32_t mask = DDS_ANY_STATE);
};

// A condition the application triggers itself, e.g. to wake a waiting thread for shutdown.
class GuardCondition : public Entity {
 public:
  explicit GuardCondition(const Participant& participant);
  // Sets or clears the trigger. noexcept, thread-safe (not async-signal-safe); not RT-safe.
  Status set(bool triggered) noexcept { return {dds_set_guardcondition(handle_, triggered)}; }
};

struct WaitResult {
  Status status;
  std::size_t triggered = 0;  // 0 on timeout
};

class WaitSet : public Entity {
 public:
  explicit WaitSet(const Participant& participant);
  // Attaches a reader (its status condition, see ReaderBase::set_status_mask), a read condition
  // or a guard condition; `token` comes back from wait() when it triggers. Throws DdsError.
  void attach(const Entity& entity, dds_attach_t token);
  void detach(const Entity& entity);
  // Blocks until an attached entity triggers or the timeout passes; the tokens of the
  // triggered entities go into `tokens` (as many as fit). noexcept; blocks: not RT-safe.
  WaitResult wait(std::span<dds_attach_t> tokens, std::chrono::nanoseconds timeout) noexcept;
};

}  // namespace adrc::dds
