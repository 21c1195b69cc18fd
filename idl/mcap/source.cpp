// File and memory sources for the reader, and the checks every recording must pass before it
// is scanned at all: it exists, is not empty and starts with the MCAP magic.
#include "idl/mcap/source.hpp"

#include <cerrno>
#include <cstring>

#include "idl/mcap/mcap.hpp"
#include "idl/mcap/records.hpp"

namespace bcnav::mcap::detail {

namespace {

class FileSource final : public Source {
 public:
  FileSource(std::FILE* f, std::uint64_t size, std::string name) : file_(f), size_(size) {
    name_ = std::move(name);
  }
  ~FileSource() override { std::fclose(file_); }
  std::uint64_t size() const override { return size_; }
  bool read(std::uint64_t offset, std::uint64_t n, Bytes& out) override {
    if (offset > size_ || n > size_ - offset) return false;
    // The old contents are not needed (growing copies nothing). A quarter to spare, never past
    // the rest of the file: the next chunks, a few percent longer or shorter, fit too.
    out.clear();
    if (n > out.capacity())
      out.reserve(static_cast<std::size_t>(std::min(n + n / 4, size_ - offset)));
    out.resize(static_cast<std::size_t>(n));
    if (n == 0) return true;
    if (fseeko(file_, static_cast<off_t>(offset), SEEK_SET) != 0) return false;
    return std::fread(out.data(), 1, out.size(), file_) == out.size();
  }

 private:
  std::FILE* file_;
  std::uint64_t size_;
};

class MemorySource final : public Source {
 public:
  explicit MemorySource(std::vector<std::uint8_t> bytes) : bytes_(std::move(bytes)) {
    name_ = "MCAP buffer";
  }
  std::uint64_t size() const override { return bytes_.size(); }
  bool read(std::uint64_t offset, std::uint64_t n, Bytes& out) override {
    if (offset > bytes_.size() || n > bytes_.size() - offset) return false;
    out.clear();
    out.append(
        std::span(bytes_).subspan(static_cast<std::size_t>(offset), static_cast<std::size_t>(n)));
    return true;
  }

 private:
  std::vector<std::uint8_t> bytes_;
};

void check_magic(Source& s) {
  if (s.size() == 0) throw Error(s.name() + " is empty");
  Bytes head;
  const std::uint64_t n = std::min<std::uint64_t>(s.size(), kMagic.size());
  if (!s.read(0, n, head)) throw Error("cannot read " + s.name());
  if (n < kMagic.size() || !std::equal(kMagic.begin(), kMagic.end(), head.begin())) {
    std::string hex;
    for (std::uint8_t b : head) {
      char buf[4];
      std::snprintf(buf, sizeof buf, "%s%02x", hex.empty() ? "" : " ", b);
      hex += buf;
    }
    throw Error(s.name() + " is not an MCAP file (magic " + hex +
                ", expected 89 4d 43 41 50 30 0d 0a)");
  }
}

}  // namespace

std::unique_ptr<Source> open_file(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (f == nullptr) throw Error("cannot open " + path + ": " + std::strerror(errno));
  if (fseeko(f, 0, SEEK_END) != 0) {
    const int e = errno;
    std::fclose(f);
    throw Error("cannot open " + path + ": " + std::strerror(e));
  }
  const off_t end = ftello(f);
  if (end < 0) {  // e.g. a directory
    const int e = errno;
    std::fclose(f);
    throw Error("cannot open " + path + ": " + std::strerror(e));
  }
  auto s = std::make_unique<FileSource>(f, static_cast<std::uint64_t>(end), path);
  check_magic(*s);
  return s;
}

std::unique_ptr<Source> from_bytes(std::vector<std::uint8_t> bytes) {
  auto s = std::make_unique<MemorySource>(std::move(bytes));
  check_magic(*s);
  return s;
}

}  // namespace bcnav::mcap::detail
