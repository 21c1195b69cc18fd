// DDS plumbing shared by every bcnav process: a participant with the TypeLookup server on, and
// typed writers and readers whose QoS comes from the topic table (topics.hpp).
//
// Writers stamp header.seq themselves so the "seq counts without gaps" contract holds for every
// publisher. Plain types are written into loaned middleware buffers (data-sharing): publishing
// a camera frame copies it once, into shared memory, and allocates nothing.
#pragma once

#include <atomic>
#include <cstdint>
#include <fastdds/dds/core/LoanableSequence.hpp>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>

#include "idl/wire/topics.hpp"

namespace bcnav::wire {

namespace dds = eprosima::fastdds::dds;

struct ParticipantOptions {
  int domain = 0;
  std::string name = "bcnav";
  bool type_lookup_client = false;  // tools that discover types they were not built with
};

// Registers the XTypes TypeObjects of every bcnav type (idempotent). Participant does it.
void register_type_objects();

class Participant {
 public:
  explicit Participant(const ParticipantOptions& options);
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  dds::DomainParticipant& get() { return *participant_; }
  dds::Publisher& publisher() { return *publisher_; }
  dds::Subscriber& subscriber() { return *subscriber_; }
  int domain() const { return domain_; }

  // The topic for `spec`, created on first use with `type` registered under spec.type_name.
  dds::Topic& topic(const TopicSpec& spec, dds::TypeSupport type);

 private:
  int domain_;
  dds::DomainParticipant* participant_ = nullptr;
  dds::Publisher* publisher_ = nullptr;
  dds::Subscriber* subscriber_ = nullptr;
};

// Counts matched endpoints; the node uses it to tell "no peer yet" from "peer lost".
class MatchCounter {
 public:
  int current() const { return current_.load(std::memory_order_relaxed); }
  int total() const { return total_.load(std::memory_order_relaxed); }

 protected:
  void update(int current_count, int change) {
    current_.store(current_count, std::memory_order_relaxed);
    if (change > 0) total_.fetch_add(change, std::memory_order_relaxed);
  }

 private:
  std::atomic<int> current_{0};
  std::atomic<int> total_{0};
};

template <class PubSubType>
class Writer : public MatchCounter, private dds::DataWriterListener {
 public:
  using Sample = typename PubSubType::type;

  Writer(Participant& participant, TopicId id) : participant_(participant), spec_(spec(id)) {
    dds::Topic& t = participant.topic(spec_, dds::TypeSupport(new PubSubType()));
    writer_ = participant.publisher().create_datawriter(&t, writer_qos(spec_), this,
                                                        dds::StatusMask::publication_matched());
    if (writer_ == nullptr) {
      throw std::runtime_error("cannot create DDS writer for topic " + std::string(spec_.name));
    }
    if (!PubSubType().is_plain()) fallback_ = std::make_unique<Sample>();
  }
  ~Writer() override { participant_.publisher().delete_datawriter(writer_); }
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  // Fills a sample with `fill(Sample&)`, stamps header.seq and writes it. Returns false when
  // the middleware refused the sample (for example a reliable reader that stopped acking).
  template <class Fill>
  bool publish(Fill&& fill) {
    void* loan = nullptr;
    Sample* sample = fallback_.get();
    if (sample == nullptr) {
      if (writer_->loan_sample(loan) != eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
        return false;
      }
      sample = static_cast<Sample*>(loan);
    }
    std::forward<Fill>(fill)(*sample);
    sample->header().seq(next_seq_);
    bool ok = writer_->write(sample);
    if (!ok && loan != nullptr) writer_->discard_loan(loan);
    if (ok) ++next_seq_;
    return ok;
  }

  std::uint64_t next_seq() const { return next_seq_; }
  // Fault injection for tests: the next sample's seq jumps by n, as if n samples were lost.
  void inject_seq_gap(std::uint64_t n) { next_seq_ += n; }
  const TopicSpec& topic() const { return spec_; }
  dds::DataWriter& raw() { return *writer_; }

 private:
  void on_publication_matched(dds::DataWriter*, const dds::PublicationMatchedStatus& s) override {
    update(s.current_count, s.current_count_change);
  }

  Participant& participant_;
  const TopicSpec& spec_;
  dds::DataWriter* writer_ = nullptr;
  std::unique_ptr<Sample> fallback_;  // for non-plain types, which cannot be loaned
  std::uint64_t next_seq_ = 0;
};

// Delivers every valid sample to `on_sample` on the middleware's listener thread. The sample
// reference is only valid during the call (it may be a loan of shared memory).
template <class PubSubType>
class Reader : public MatchCounter, private dds::DataReaderListener {
 public:
  using Sample = typename PubSubType::type;
  using Callback = std::function<void(const Sample&, const dds::SampleInfo&)>;

  Reader(Participant& participant, TopicId id, Callback on_sample)
      : participant_(participant), spec_(spec(id)), on_sample_(std::move(on_sample)) {
    dds::Topic& t = participant.topic(spec_, dds::TypeSupport(new PubSubType()));
    dds::StatusMask mask = dds::StatusMask::data_available();
    mask << dds::StatusMask::subscription_matched();
    reader_ = participant.subscriber().create_datareader(&t, reader_qos(spec_), this, mask);
    if (reader_ == nullptr) {
      throw std::runtime_error("cannot create DDS reader for topic " + std::string(spec_.name));
    }
  }
  ~Reader() override {
    reader_->set_listener(nullptr);
    participant_.subscriber().delete_datareader(reader_);
  }
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;

  const TopicSpec& topic() const { return spec_; }
  dds::DataReader& raw() { return *reader_; }

 private:
  void on_data_available(dds::DataReader* reader) override {
    dds::LoanableSequence<Sample> data;
    dds::SampleInfoSeq infos;
    while (reader->take(data, infos) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
      for (dds::LoanableCollection::size_type i = 0; i < infos.length(); ++i) {
        if (infos[i].valid_data) on_sample_(data[i], infos[i]);
      }
      reader->return_loan(data, infos);
    }
  }
  void on_subscription_matched(dds::DataReader*, const dds::SubscriptionMatchedStatus& s) override {
    update(s.current_count, s.current_count_change);
  }

  Participant& participant_;
  const TopicSpec& spec_;
  Callback on_sample_;
  dds::DataReader* reader_ = nullptr;
};

}  // namespace bcnav::wire
