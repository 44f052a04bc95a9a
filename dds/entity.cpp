#include "dds/entity.hpp"

#include <thread>

namespace adrc::dds {

Entity::~Entity() {
  reset();
}

Entity::Entity(Entity&& other) noexcept : handle_(other.handle_) {
  other.handle_ = 0;
}

Entity& Entity::operator=(Entity&& other) noexcept {
  if (this != &other) {
    reset();
    handle_ = other.handle_;
    other.handle_ = 0;
  }
  return *this;
}

void Entity::reset() noexcept {
  if (handle_ > 0) {
    // Fails harmlessly (ALREADY_DELETED) when a parent was deleted first.
    (void)dds_delete(handle_);
  }
  handle_ = 0;
}

Participant::Participant(dds_domainid_t domain_id, const Qos* qos)
    : Entity(check(dds_create_participant(domain_id, qos != nullptr ? qos->get() : nullptr, nullptr),
                   "dds_create_participant(domain " + std::to_string(domain_id) + ")")),
      domain_id_(domain_id) {}

TopicBase::TopicBase(const Participant& participant, const dds_topic_descriptor_t* descriptor,
                     std::string name)
    : Entity(
          check(dds_create_topic(participant.handle(), descriptor, name.c_str(), nullptr, nullptr),
                "dds_create_topic(name '" + name + "', type " + descriptor->m_typename + ")")),
      name_(std::move(name)) {}

WriterBase::WriterBase(const Participant& participant, const TopicBase& topic, const Qos& qos)
    : Entity(check(dds_create_writer(participant.handle(), topic.handle(), qos.get(), nullptr),
                   "dds_create_writer(topic '" + topic.name() + "')")),
      topic_name_(topic.name()) {}

Status WriterBase::wait_for_acks(std::chrono::nanoseconds timeout) noexcept {
  return {dds_wait_for_acks(handle_, to_dds_duration(timeout))};
}

Status WriterBase::assert_liveliness() noexcept {
  return {dds_assert_liveliness(handle_)};
}

MatchedCount WriterBase::matched_readers() const noexcept {
  dds_publication_matched_status_t st{};
  const dds_return_t rc = dds_get_publication_matched_status(handle_, &st);
  return {Status{rc}, rc >= 0 ? st.current_count : 0u};
}

namespace {
constexpr std::chrono::milliseconds kMatchPollPeriod{10};
}  // namespace

bool WriterBase::wait_for_readers(std::uint32_t n,
                                  std::chrono::nanoseconds timeout) const noexcept {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    const MatchedCount m = matched_readers();
    if (!m.status.ok()) return false;
    if (m.count >= n) return true;
    if (std::chrono::steady_clock::now() >= deadline) return false;
    std::this_thread::sleep_for(kMatchPollPeriod);
  }
}

ReaderBase::ReaderBase(const Participant& participant, const TopicBase& topic, const Qos& qos)
    : Entity(check(dds_create_reader(participant.handle(), topic.handle(), qos.get(), nullptr),
                   "dds_create_reader(topic '" + topic.name() + "')")),
      topic_name_(topic.name()) {}

MatchedCount ReaderBase::matched_writers() const noexcept {
  dds_subscription_matched_status_t st{};
  const dds_return_t rc = dds_get_subscription_matched_status(handle_, &st);
  return {Status{rc}, rc >= 0 ? st.current_count : 0u};
}

LivelinessStatus ReaderBase::liveliness_changed() noexcept {
  LivelinessStatus out;
  out.status.rc = dds_get_liveliness_changed_status(handle_, &out.value);
  return out;
}

void ReaderBase::set_status_mask(std::uint32_t mask) {
  check(dds_set_status_mask(handle_, mask), "dds_set_status_mask(reader of '" + topic_name_ + "')");
}

ReadCondition::ReadCondition(const ReaderBase& reader, std::uint32_t mask)
    : Entity(check(dds_create_readcondition(reader.handle(), mask),
                   "dds_create_readcondition(reader of '" + reader.topic_name() + "')")) {}

GuardCondition::GuardCondition(const Participant& participant)
    : Entity(check(dds_create_guardcondition(participant.handle()), "dds_create_guardcondition")) {}

WaitSet::WaitSet(const Participant& participant)
    : Entity(check(dds_create_waitset(participant.handle()), "dds_create_waitset")) {}

void WaitSet::attach(const Entity& entity, dds_attach_t token) {
  check(dds_waitset_attach(handle_, entity.handle(), token),
        "dds_waitset_attach(entity " + std::to_string(entity.handle()) + ")");
}

void WaitSet::detach(const Entity& entity) {
  check(dds_waitset_detach(handle_, entity.handle()),
        "dds_waitset_detach(entity " + std::to_string(entity.handle()) + ")");
}

WaitResult WaitSet::wait(std::span<dds_attach_t> tokens,
                         std::chrono::nanoseconds timeout) noexcept {
  const dds_return_t rc = dds_waitset_wait(handle_, tokens.empty() ? nullptr : tokens.data(),
                                           tokens.size(), to_dds_duration(timeout));
  return {Status{rc}, rc > 0 ? static_cast<std::size_t>(rc) : 0u};
}

}  // namespace adrc::dds
