// DDS plumbing shared by every bcnav process: a participant with the TypeLookup server on and,
// with a secure folder, DDS-Security; and typed writers and readers whose QoS comes from the
// topic table (topics.hpp).
//
// Writers stamp header.seq themselves so the "seq counts every sample" contract holds for every
// publisher. Plain types are written into loaned middleware buffers (data-sharing): publishing
// a camera frame copies it once, into shared memory, and allocates nothing.
#pragma once

#include <atomic>
#include <cstdint>
#include <fastdds/dds/core/LoanableSequence.hpp>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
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
#include <string_view>
#include <utility>

#include "idl/wire/guarded_type.hpp"
#include "idl/wire/topics.hpp"

namespace bcnav::wire {

namespace dds = eprosima::fastdds::dds;

struct ParticipantOptions {
  int domain = 0;
  std::string name = "bcnav";
  bool type_lookup_client = false;  // tools that discover types they were not built with
  // DDS-Security (docs/topics.md#security): the folder tools/make-secure-dir.sh wrote, and the
  // identity in it this participant authenticates as (one of kSecureIdentities). Empty
  // secure_dir: security off, and anyone on the domain can read the sensors and drive.
  std::string secure_dir{};
  std::string identity{};
};

// The identities tools/make-secure-dir.sh makes, and what each may do (idl/wire/endpoints.hpp,
// security_roles()): the simulation (bcnav-sim, bcnav-replay), the controller, the recorder
// and a read-only inspection tool (bcnav-topic, bcnav-experiment's monitor).
inline constexpr std::string_view kSecureIdentities[] = {"sim", "controller", "recorder",
                                                         "inspector"};

// The files of `identity` in a secure folder, in the layout make-secure-dir.sh writes.
struct SecureFiles {
  std::string identity_ca;     // ca_cert.pem: the identity CA (also the permissions CA)
  std::string certificate;     // <identity>_cert.pem
  std::string private_key;     // <identity>_key.pem
  std::string governance;      // governance.p7s (signed by the CA)
  std::string permissions;     // permissions_<identity>.p7s (signed by the CA)
  std::string permissions_ca;  // ca_cert.pem
};
// Throws std::runtime_error naming the identity when it is not one of kSecureIdentities, or the
// file when one is missing or unreadable (paths are made absolute).
SecureFiles secure_files(const std::string& dir, const std::string& identity);

// The QoS every bcnav participant starts from, the introspection tools' too: Fast DDS's default
// profile (an XML file's, when FASTRTPS_DEFAULT_PROFILES_FILE names one), named `name`.
dds::DomainParticipantQos base_participant_qos(const std::string& name);

// Creates a participant on `domain` with `qos`, a listener and its mask. Unless `qos` fixes a
// participant id (an XML profile may), it gets unused_participant_id() (participant_id.hpp):
// one whose shared-memory ports no process ever listened on, chosen while holding a lock that
// other bcnav processes starting on the same domain wait for. nullptr when the middleware
// refuses. Every bcnav participant, the introspection tools' too, is made here and deleted
// with delete_domain_participant().
dds::DomainParticipant* create_domain_participant(
    int domain, dds::DomainParticipantQos qos, dds::DomainParticipantListener* listener = nullptr,
    const dds::StatusMask& mask = dds::StatusMask::all());
// Deletes what create_domain_participant() made (its contained entities first).
void delete_domain_participant(dds::DomainParticipant* participant);

// Sets the DDS-Security properties (PKI-DH authentication, Access-Permissions access control,
// AES-GCM-GMAC encryption) of `identity` in `dir` on `qos`. Every bcnav participant, the
// introspection tools' too, gets its security here. Throws like secure_files().
void apply_security(dds::DomainParticipantQos& qos, const std::string& dir,
                    const std::string& identity);

// The one line every DDS program prints at start-up without --secure.
std::string security_off_warning(int domain);
// Prints security_off_warning(domain) on stderr, prefixed with `program`, when `secure_dir` is
// empty; else nothing.
void warn_if_insecure(const char* program, const std::string& secure_dir, int domain);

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
  // The identity it authenticates as; empty with security off.
  const std::string& identity() const { return identity_; }
  // " (DDS-Security: identity X may not ...)" for an endpoint the middleware refused; "" when
  // security is off.
  std::string refusal_hint(bool writer) const;

  // The topic for `spec`, created on first use with `type` registered under spec.type_name.
  dds::Topic& topic(const TopicSpec& spec, dds::TypeSupport type);

 private:
  int domain_;
  std::string identity_;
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
    dds::Topic& t = participant.topic(spec_, dds::TypeSupport(new GuardedType<PubSubType>()));
    writer_ = participant.publisher().create_datawriter(&t, writer_qos(spec_), this,
                                                        dds::StatusMask::publication_matched());
    if (writer_ == nullptr) {
      throw std::runtime_error("cannot create DDS writer for topic " + std::string(spec_.name) +
                               participant.refusal_hint(true));
    }
    if (!PubSubType().is_plain()) fallback_ = std::make_unique<Sample>();
  }
  ~Writer() override { participant_.publisher().delete_datawriter(writer_); }
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  // Fills a sample with `fill(Sample&)`, stamps header.seq and writes it. Returns false when
  // the middleware refused the sample (no loan, or a reliable reader that stopped acking). A
  // refused sample is lost like one lost on the wire: it consumes its seq, so the readers
  // count it among the missing.
  template <class Fill>
  bool publish(Fill&& fill) {
    const std::uint64_t seq = next_seq_++;
    void* loan = nullptr;
    Sample* sample = fallback_.get();
    if (sample == nullptr) {
      if (writer_->loan_sample(loan) != eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
        return false;
      }
      sample = static_cast<Sample*>(loan);
    }
    std::forward<Fill>(fill)(*sample);
    sample->header().seq(seq);
    const bool ok = writer_->write(sample);
    if (!ok && loan != nullptr) writer_->discard_loan(loan);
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
    dds::Topic& t = participant.topic(spec_, dds::TypeSupport(new GuardedType<PubSubType>()));
    dds::StatusMask mask = dds::StatusMask::data_available();
    mask << dds::StatusMask::subscription_matched();
    reader_ = participant.subscriber().create_datareader(&t, reader_qos(spec_), this, mask);
    if (reader_ == nullptr) {
      throw std::runtime_error("cannot create DDS reader for topic " + std::string(spec_.name) +
                               participant.refusal_hint(false));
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
