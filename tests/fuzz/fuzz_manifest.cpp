// Fuzz target: the plugin manifest reader (core/src/loader.cpp, check_manifest). The bytes
// describe a manifest as a plugin library could lay it out -- counts, ABI versions, kinds,
// strings (null, empty, huge, unterminated within 4 KiB), parameter tables with any types,
// bounds, defaults and choices -- and the checks must refuse every lie they can see with a
// PluginLoadError. Memory the manifest does not point at is never read (a count larger than its
// array cannot be told apart from a valid one, so arrays are always as long as claimed, unless
// the claim is over the limits, which must be refused before any entry is read).
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <deque>
#include <string>
#include <vector>

#include "fuzz_support.hpp"
#include "manifest_check.hpp"

namespace {

using namespace inklearn;

class Bytes {
 public:
  Bytes(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}
  template <class T>
  T take() {
    T value{};
    const std::size_t n = std::min(sizeof(T), size_);
    std::memcpy(&value, data_, n);
    data_ += n;
    size_ -= n;
    return value;
  }
  std::uint8_t byte() { return take<std::uint8_t>(); }
  std::string text() {
    const std::size_t n = std::min<std::size_t>(byte(), size_);
    std::string s(reinterpret_cast<const char*>(data_), n);
    data_ += n;
    size_ -= n;
    return s;
  }

 private:
  const std::uint8_t* data_;
  std::size_t size_;
};

Plugin* no_factory(const Params&) { return nullptr; }

// Owns every string and table the fuzzed manifest points into.
struct Arena {
  std::deque<std::string> strings;
  std::deque<std::vector<ParamSpec>> tables;
  std::deque<PluginDescriptor> descriptors;
  std::vector<const PluginDescriptor*> list;

  // null, the core build id, a JSON-ish default, an overlong run of 'x', or fuzzed text.
  const char* string(Bytes& in) {
    switch (in.byte() % 6) {
      case 0:
        return nullptr;
      case 1:
        return core_build_id();
      case 2:
        return strings.emplace_back(std::to_string(static_cast<int>(in.byte()))).c_str();
      case 3:
        return strings.emplace_back(std::string(kMaxManifestText + 1 + in.byte(), 'x')).c_str();
      default:
        return strings.emplace_back(in.text()).c_str();
    }
  }

  ParamSpec spec(Bytes& in) {
    ParamSpec s{};
    s.name = string(in);
    const std::uint8_t t = in.byte();
    s.type = static_cast<ParamType>(t < 200 ? 1 + t % 5 : in.take<std::uint32_t>());
    s.default_json = string(in);
    const std::uint8_t bounds = in.byte();
    s.min = bounds < 128 ? static_cast<double>(static_cast<std::int8_t>(in.byte())) : in.take<double>();
    s.max = bounds < 128 ? s.min + in.byte() : in.take<double>();
    s.choices = string(in);
    s.allow_auto = (in.byte() & 1) != 0;
    s.doc = string(in);
    return s;
  }

  const PluginDescriptor* descriptor(Bytes& in) {
    if (in.byte() == 0) return nullptr;
    PluginDescriptor d{};
    d.abi_version = in.byte() < 240 ? kAbiVersion : in.take<std::uint32_t>();
    const std::uint8_t k = in.byte();
    d.kind = static_cast<PluginKind>(k < 240 ? 1 + k % 6 : in.take<std::uint32_t>());
    d.id = string(in);
    d.version = string(in);
    d.summary = string(in);
    d.build_id = in.byte() < 200 ? core_build_id() : string(in);
    const std::uint8_t rows = in.byte();
    auto& table = tables.emplace_back();
    for (std::size_t i = 0; i < rows % 8; ++i) table.push_back(spec(in));
    d.params = (rows == 255 || table.empty()) ? nullptr : table.data();
    // rows >= 248: a count beyond the limit over a short table, refused before it is read.
    d.n_params = rows >= 248 ? kMaxParams + 1 + rows : table.size();
    d.create = in.byte() < 250 ? &no_factory : nullptr;
    return &descriptors.emplace_back(d);
  }
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Bytes in(data, size);
  Arena arena;
  PluginManifest m{};
  m.abi_version = in.byte() < 240 ? kAbiVersion : in.take<std::uint32_t>();
  const std::uint8_t count = in.byte();
  for (std::size_t i = 0; i < count % 5; ++i) arena.list.push_back(arena.descriptor(in));
  m.plugins = (count == 255 || arena.list.empty()) ? nullptr : arena.list.data();
  // count >= 250: a claim over the limit (kept beyond what the array holds), refused unread.
  m.count = count >= 250 ? 1000u + count : static_cast<std::uint32_t>(arena.list.size());
  const bool null_manifest = count == 254;
  fuzz::expect_clean([&] {
    const auto found = check_manifest(null_manifest ? nullptr : &m, "fuzz.so", {});
    for (const PluginDescriptor* d : found) {  // a table that passed must be usable
      const ParamTable table{d->params, d->n_params};
      (void)params_schema(table);
      (void)Params::resolve(table, nullptr, "/params");
    }
  });
  return 0;
}
