// bcnav-topic echo: samples of a topic decoded with the DynamicType the TypeResolver found,
// printed as text, one field, or CSV. The listener thread only copies the bytes; decoding and
// printing happen on the main thread, so a slow terminal never stalls the middleware.
#include <fastrtps/types/DynamicDataFactory.h>

#include <condition_variable>
#include <deque>
#include <iostream>
#include <mutex>
#include <vector>

#include "tools/introspect/decoder.hpp"
#include "tools/introspect/printer.hpp"
#include "tools/introspect/raw_reader.hpp"
#include "tools/topic/common.hpp"

namespace bcnav::tools::topic {

int run_echo(const CommonOptions& o, const std::string& topic_name, bool once, bool full,
             const std::string& field, bool csv, long count) {
  introspect::IntrospectionParticipant p(o.domain, "bcnav-topic", o.secure_dir, "inspector");
  const introspect::TopicInfo topic = wait_for_topic(p, topic_name, o);
  const std::string type_name = *topic.type_names.begin();
  const auto resolved = p.types().resolve(type_name, to_ms(o.timeout_s));
  if (!resolved) {
    throw UserError("cannot resolve type '" + type_name + "' of topic '" + topic_name +
                    "' (no TypeLookup answer, no TypeObject in discovery, not a bcnav type)");
  }
  introspect::Decoder decoder(resolved->type);
  introspect::PrintOptions po{full, 8};
  if (!field.empty()) {
    // Check the path against the type before waiting for data: a typo is reported at once.
    auto empty = eprosima::fastrtps::types::DynamicData_ptr(
        eprosima::fastrtps::types::DynamicDataFactory::get_instance()->create_data(resolved->type));
    try {
      (void)introspect::field_text(*empty, resolved->type, field, po);
    } catch (const std::invalid_argument& e) {
      // An index beyond an empty sequence is fine here; an unknown member is not.
      if (std::string(e.what()).find("out of range") == std::string::npos)
        throw UserError(e.what());
    }
  }
  if (once) count = 1;

  std::mutex mutex;
  std::condition_variable cv;
  std::deque<std::vector<std::uint8_t>> queue;
  introspect::RawReader reader(p.readers(), topic, [&](const introspect::RawSample& s) {
    std::lock_guard lock(mutex);
    if (queue.size() < 256) queue.emplace_back(s.cdr.begin(), s.cdr.end());
    cv.notify_one();
  });

  if (csv) std::cout << introspect::csv_line(introspect::csv_header(resolved->type, po)) << '\n';
  const auto deadline = o.duration_s > 0 ? std::chrono::steady_clock::now() + to_ms(o.duration_s)
                                         : std::chrono::steady_clock::time_point::max();
  long printed = 0;
  while (!hal::stop_requested() && (count <= 0 || printed < count) &&
         std::chrono::steady_clock::now() < deadline) {
    std::vector<std::uint8_t> bytes;
    {
      std::unique_lock lock(mutex);
      cv.wait_for(lock, std::chrono::milliseconds(50), [&] { return !queue.empty(); });
      if (queue.empty()) continue;
      bytes = std::move(queue.front());
      queue.pop_front();
    }
    try {
      auto data = decoder.decode(bytes);
      if (csv) {
        std::cout << introspect::csv_line(introspect::csv_row(*data, resolved->type, po)) << '\n';
      } else if (!field.empty()) {
        std::cout << introspect::field_text(*data, resolved->type, field, po) << '\n';
      } else {
        std::cout << introspect::to_text(*data, resolved->type, po) << "---\n";
      }
      std::cout.flush();
    } catch (const std::exception& e) {
      std::cerr << "bcnav-topic: " << topic_name << ": " << e.what() << '\n';
    }
    ++printed;
  }
  if (reader.lost() > 0) std::cerr << "bcnav-topic: " << reader.lost() << " samples lost\n";
  if (count > 0 && printed < count) {
    std::cerr << "bcnav-topic: received " << printed << " of " << count << " samples on '"
              << topic_name << "'\n";
    return 1;
  }
  return 0;
}

}  // namespace bcnav::tools::topic
