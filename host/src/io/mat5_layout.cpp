#include "io/mat5_layout.hpp"

#include <zlib.h>

#include <algorithm>
#include <cstring>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

#include "inklearn/core/errors.hpp"

// The layout is MathWorks' "MAT-File Format" (MATLAB 5.0): a 128-byte header (text, subsystem
// offset, version 0x0100, endian indicator "IM"), then data elements. Each element has an 8-byte
// tag (type, byte count) or, for at most 4 bytes, a small tag (byte count in the upper 16 bits of
// the type word, data in the second word). A variable is an miMATRIX element (array flags,
// dimensions, name, then by class: the real and imaginary data; each cell as an miMATRIX; or the
// field name length, the field names and each field as an miMATRIX), or an miCOMPRESSED element
// holding one miMATRIX deflated with zlib. The walk below takes only what libmatio reads the same
// way (checked against its mat5.c: ReadNextCell, ReadNextStructField, ReadRankDims).

namespace inklearn::host {
namespace {

namespace fs = std::filesystem;

// Tag types.
constexpr std::uint32_t kInt8 = 1, kUint8 = 2, kInt16 = 3, kUint16 = 4, kInt32 = 5, kUint32 = 6, kSingle = 7,
                        kDouble = 9, kInt64 = 12, kUint64 = 13, kMatrix = 14, kCompressed = 15, kUtf8 = 16, kUtf16 = 17,
                        kUtf32 = 18;
// Array classes (the low byte of the array flags).
constexpr std::uint32_t kCellClass = 1, kStructClass = 2, kCharClass = 4;
constexpr std::uint32_t kComplexFlag = 0x0800;

/// Bytes of one element stored with tag type `type`; 0 for a type that holds no numbers.
std::uint64_t stored_size(std::uint32_t type, bool chars) {
  switch (type) {
    case kInt8:
    case kUint8:
      return 1;
    case kInt16:
    case kUint16:
      return 2;
    case kInt32:
    case kUint32:
    case kSingle:
      return 4;
    case kDouble:
    case kInt64:
    case kUint64:
      return 8;
    case kUtf8:
      return chars ? 1 : 0;
    case kUtf16:
      return chars ? 2 : 0;
    case kUtf32:
      return chars ? 4 : 0;
    default:
      return 0;
  }
}

/// Bytes of one element of class `cls` in memory (what matio allocates per element); 0 for the
/// classes that are not numeric or character arrays.
std::uint64_t class_size(std::uint32_t cls) {
  switch (cls) {
    case kCharClass:
      return 4;  // at most (UTF-32)
    case 6:      // double
    case 14:     // int64
    case 15:
      return 8;  // uint64
    case 7:      // single
    case 12:     // int32
    case 13:
      return 4;  // uint32
    case 10:     // int16
    case 11:
      return 2;  // uint16
    case 8:      // int8
    case 9:
      return 1;  // uint8
    default:
      return 0;
  }
}

std::string class_name(std::uint32_t cls) {
  static const char* const names[] = {"unknown", "cell",   "struct",          "object", "char",   "sparse", "double",
                                      "single",  "int8",   "uint8",           "int16",  "uint16", "int32",  "uint32",
                                      "int64",   "uint64", "function handle", "opaque"};
  if (cls < sizeof(names) / sizeof(names[0])) return names[cls];
  return "unknown (" + std::to_string(cls) + ")";
}

std::string bytes_text(std::uint64_t n) {
  if (n >= (1ull << 20) && n % (1ull << 20) == 0) return std::to_string(n >> 20) + " MiB";
  return std::to_string(n) + " bytes";
}

/// A variable or field name as it may appear in a message: printable ASCII, at most 63 characters.
std::string printable(const unsigned char* p, std::size_t n) {
  std::string out;
  for (std::size_t i = 0; i < n && p[i] != '\0' && out.size() < 63; ++i)
    out += (p[i] >= 0x20 && p[i] < 0x7f) ? static_cast<char>(p[i]) : '?';
  return out;
}

struct Bytes {
  const unsigned char* p;
  std::size_t size;
};

struct Element {
  std::uint32_t type = 0;
  std::uint64_t bytes = 0;
  std::size_t data = 0;  ///< offset of the element's data
  std::size_t next = 0;  ///< offset after it (and its padding to 8 bytes, as far as its parent goes)
  bool small = false;
};

class Walker {
 public:
  Walker(std::string file, const Mat5Limits& limits, bool swap)
      : file_(std::move(file)), limits_(limits), swap_(swap) {}

  /// The variable in `b` whose miMATRIX data starts at `data` and holds `bytes` bytes.
  void variable(const Bytes& b, std::size_t data, std::uint64_t bytes, const std::string& where) {
    declared_ = 0;
    array(b, data, bytes, where, 1, Role::kVariable);
  }

  std::uint32_t word(const unsigned char* p) const {
    std::uint32_t w;
    std::memcpy(&w, p, 4);
    return swap_ ? __builtin_bswap32(w) : w;
  }

  [[noreturn]] void fail(const std::string& where, const std::string& what) const {
    throw DataError(file_ + ": " + where + " " + what);
  }

 private:
  enum class Role { kVariable, kCell, kField };

  Element tag(const Bytes& b, std::size_t off, std::size_t end, const std::string& where, const char* what) const {
    if (end < off || end - off < 8)
      fail(where, std::string("is cut short: its ") + what + " needs an 8-byte tag, " +
                      std::to_string(end < off ? 0 : end - off) + " bytes remain");
    Element e;
    const std::uint32_t w0 = word(b.p + off);
    if ((w0 >> 16) != 0) {
      e.small = true;
      e.type = w0 & 0xffffu;
      e.bytes = w0 >> 16;
      if (e.bytes > 4)
        fail(where, std::string("has a damaged ") + what + " tag (a small element of " + std::to_string(e.bytes) +
                        " bytes; at most 4 fit)");
      e.data = off + 4;
      e.next = off + 8;
      return e;
    }
    e.type = w0;
    e.bytes = word(b.p + off + 4);
    e.data = off + 8;
    if (e.bytes > end - e.data)
      fail(where, std::string("declares ") + std::to_string(e.bytes) + " bytes for its " + what + " but only " +
                      std::to_string(end - e.data) + " remain in it");
    e.next = static_cast<std::size_t>(std::min<std::uint64_t>(e.data + ((e.bytes + 7) / 8) * 8, end));
    return e;
  }

  void declare(const std::string& where, std::uint64_t bytes, const std::string& what) {
    if (bytes > limits_.max_variable_bytes - declared_)
      fail(where, "declares " + what + "; with the rest of its variable that is more than the " +
                      bytes_text(limits_.max_variable_bytes) + " a variable may take (a LASA file needs under 1 MiB)");
    declared_ += bytes;
  }

  void count(const std::string& where) {
    if (++arrays_ > limits_.max_arrays)
      fail(where, "is one array too many: the file may hold " + std::to_string(limits_.max_arrays) +
                      " arrays (a LASA file holds about 45)");
  }

  void array(const Bytes& b, std::size_t data, std::uint64_t bytes, std::string where, int depth, Role role) {
    count(where);
    if (depth > limits_.max_depth)
      fail(where, "is at level " + std::to_string(depth) + " of nested cells and structs; " +
                      std::to_string(limits_.max_depth) + " levels are read (a LASA file has 3)");
    const std::size_t end = data + static_cast<std::size_t>(bytes);
    const Element flags = tag(b, data, end, where, "array flags");
    if (flags.small || flags.type != kUint32 || flags.bytes != 8)
      fail(where, "has damaged array flags (tag type " + std::to_string(flags.type) + ", " +
                      std::to_string(flags.bytes) + " bytes; expected uint32, 8 bytes)");
    const std::uint32_t flag_word = word(b.p + flags.data);
    const std::uint32_t cls = flag_word & 0xffu;
    const bool complex = (flag_word & kComplexFlag) != 0;
    const Element dims = tag(b, flags.next, end, where, "dimensions");
    const Element name = tag(b, dims.next, end, where, "name");
    if (name.type != kInt8) fail(where, "has a damaged name (tag type " + std::to_string(name.type) + ", not int8)");
    if (role == Role::kVariable) {
      const std::string n = printable(b.p + name.data, static_cast<std::size_t>(name.bytes));
      where = "variable '" + (n.empty() ? std::string("?") : n) + "'";
    } else if (role == Role::kField && name.bytes != 0) {
      fail(where, "has a name of its own (" + std::to_string(name.bytes) + " bytes); a struct field's array has none");
    }
    if (dims.small || dims.type != kInt32 || dims.bytes % 4 != 0 || dims.bytes < 8 || dims.bytes > 13 * 4)
      fail(where, "has damaged dimensions (tag type " + std::to_string(dims.type) + ", " + std::to_string(dims.bytes) +
                      " bytes; expected 2 to 13 int32 values)");
    std::uint64_t elements = 1;
    bool overflow = false;
    std::string shape;
    for (std::size_t i = 0; i < dims.bytes / 4; ++i) {
      const std::uint32_t d = word(b.p + dims.data + 4 * i);
      shape += (i == 0 ? "" : " x ") + std::to_string(d);
      overflow = overflow || __builtin_mul_overflow(elements, std::uint64_t{d}, &elements);
    }
    if (overflow) fail(where, "declares " + shape + " elements, a count that overflows 64 bits");
    std::size_t off = name.next;

    if (cls == kCellClass) {
      if (elements > limits_.max_variable_bytes / 8)
        fail(where, "declares " + shape + " cells, more than the " + bytes_text(limits_.max_variable_bytes) +
                        " a variable may take");
      declare(where, elements * 8, shape + " cells (" + std::to_string(elements * 8) + " bytes of cell pointers)");
      if (elements > (end - off) / 8)
        fail(where, "declares " + shape + " cells but its remaining " + std::to_string(end - off) +
                        " bytes hold at most " + std::to_string((end - off) / 8));
      for (std::uint64_t i = 0; i < elements; ++i)
        child(b, off, end, where, depth, Role::kCell, "{" + std::to_string(i + 1) + "}");
      return;
    }
    if (cls == kStructClass) {
      const Element length = tag(b, off, end, where, "field name length");
      if (!length.small || length.type != kInt32 || length.bytes != 4)
        fail(where, "has a damaged field name length (expected a small int32 element)");
      const std::uint32_t name_size = word(b.p + length.data);
      if (name_size == 0 || name_size > 256)
        fail(where, "declares field names of " + std::to_string(name_size) + " bytes; 1 to 256 are read");
      const Element names = tag(b, length.next, end, where, "field names");
      if (names.type != kInt8 || names.bytes % name_size != 0)
        fail(where, "has damaged field names (" + std::to_string(names.bytes) + " bytes of type " +
                        std::to_string(names.type) + " for names of " + std::to_string(name_size) + " bytes)");
      const std::uint64_t fields = names.bytes / name_size;
      if (fields > limits_.max_arrays)
        fail(where, "declares " + std::to_string(fields) + " fields; at most " + std::to_string(limits_.max_arrays) +
                        " are read (a LASA demo has 5)");
      std::vector<std::string> field_names;
      for (std::uint64_t k = 0; k < fields; ++k)
        field_names.push_back(printable(b.p + names.data + k * name_size, name_size));
      off = names.next;
      std::uint64_t slots = 0;
      if (__builtin_mul_overflow(elements, fields, &slots) || slots > limits_.max_variable_bytes / 8)
        fail(where, "declares " + shape + " structs of " + std::to_string(fields) + " fields, more than the " +
                        bytes_text(limits_.max_variable_bytes) + " a variable may take");
      declare(where, slots * 8,
              shape + " structs of " + std::to_string(fields) + " fields (" + std::to_string(slots * 8) +
                  " bytes of field pointers)");
      if (slots > (end - off) / 8)
        fail(where, "declares " + shape + " structs of " + std::to_string(fields) + " fields but its remaining " +
                        std::to_string(end - off) + " bytes hold at most " + std::to_string((end - off) / 8) +
                        " field arrays");
      // Over the field arrays, not the elements: a struct without fields may declare any count.
      for (std::uint64_t s = 0; s < slots; ++s)
        child(b, off, end, where, depth, Role::kField,
              (elements == 1 ? "" : "(" + std::to_string(s / fields + 1) + ")") + "." + field_names[s % fields]);
      return;
    }
    const std::uint64_t size = class_size(cls);
    if (size == 0)
      fail(where, "is a MATLAB " + class_name(cls) +
                      " array; a LASA file holds only cells, structs and numeric or character arrays");
    if (elements > limits_.max_variable_bytes / size)
      fail(where, "declares " + shape + " elements of class " + class_name(cls) + ", more than the " +
                      bytes_text(limits_.max_variable_bytes) + " a variable may take");
    declare(where, elements * size * (complex ? 2 : 1),
            shape + " elements of class " + class_name(cls) + " (" +
                std::to_string(elements * size * (complex ? 2 : 1)) + " bytes)");
    for (int part = 0; part < (complex ? 2 : 1); ++part) {
      if (elements == 0 && off >= end) break;  // an empty array may end without a data element
      const char* what = part == 0 ? "data" : "imaginary data";
      const Element values = tag(b, off, end, where, what);
      const std::uint64_t stored = stored_size(values.type, cls == kCharClass);
      if (stored == 0)
        fail(where, std::string("has ") + what + " of tag type " + std::to_string(values.type) +
                        ", which holds no values of class " + class_name(cls));
      if (elements > values.bytes / stored)
        fail(where, "declares " + shape + " elements of class " + class_name(cls) + " (" +
                        std::to_string(elements * stored) + " bytes as stored) but its " + what + " holds " +
                        std::to_string(values.bytes) + " bytes");
      off = values.next;
    }
  }

  /// The next miMATRIX element of a cell or struct at `off` (advanced past it), named `where` + `suffix`.
  void child(const Bytes& b, std::size_t& off, std::size_t end, const std::string& where, int depth, Role role,
             const std::string& suffix) {
    std::string at = where;
    if (at.rfind("variable '", 0) == 0)
      at = "variable '" + at.substr(10, at.size() - 11) + suffix + "'";
    else
      at += suffix;
    const Element e = tag(b, off, end, at, "array");
    if (e.small || e.type != kMatrix)
      fail(at, "is not an array (tag type " + std::to_string(e.type) + " where miMATRIX belongs)");
    if (e.bytes % 8 != 0) fail(at, "declares " + std::to_string(e.bytes) + " bytes, not a multiple of 8");
    if (e.bytes > 0)
      array(b, e.data, e.bytes, at, depth + 1, role);
    else
      count(at);
    off = e.data + static_cast<std::size_t>(e.bytes);
  }

  std::string file_;
  Mat5Limits limits_;
  bool swap_;
  std::uint64_t declared_ = 0;
  std::size_t arrays_ = 0;
};

/// Inflates one miCOMPRESSED element (a complete zlib stream) up to `limit` bytes; `too_much`
/// says which limit that is.
std::vector<unsigned char> inflate_variable(const Walker& w, const unsigned char* p, std::size_t n, std::uint64_t limit,
                                            const std::string& where, const std::string& too_much) {
  z_stream z{};
  if (inflateInit(&z) != Z_OK) w.fail(where, "cannot be inflated (zlib would not start)");
  z.next_in = const_cast<unsigned char*>(p);
  z.avail_in = static_cast<uInt>(n);
  std::vector<unsigned char> out;
  int rc = Z_OK;
  while (rc == Z_OK) {
    if (out.size() >= limit) {
      inflateEnd(&z);
      w.fail(where, too_much);
    }
    const std::size_t have = out.size();
    out.resize(std::min<std::uint64_t>(limit, have + (1u << 16)));
    z.next_out = out.data() + have;
    z.avail_out = static_cast<uInt>(out.size() - have);
    rc = inflate(&z, Z_NO_FLUSH);
    out.resize(out.size() - z.avail_out);
  }
  const std::string message = z.msg != nullptr ? z.msg : "";
  inflateEnd(&z);
  if (rc != Z_STREAM_END)
    w.fail(where, rc == Z_BUF_ERROR
                      ? "has compressed data that ends before its zlib stream does"
                      : "has damaged compressed data (zlib: " + (message.empty() ? std::to_string(rc) : message) + ")");
  return out;
}

}  // namespace

void check_mat5_layout(const fs::path& path, const Mat5Limits& limits) {
  const std::string file = path.string();
  std::error_code ec;
  const std::uintmax_t file_size = fs::file_size(path, ec);
  if (ec) throw DataError(file + ": cannot read the file (" + ec.message() + ")");
  if (file_size > limits.max_file_bytes)
    throw DataError(file + ": is " + std::to_string(file_size) + " bytes, more than the " +
                    bytes_text(limits.max_file_bytes) + " a LASA .mat file may have (the LASA files are under 1 MiB)");
  std::vector<unsigned char> bytes(static_cast<std::size_t>(file_size));
  std::ifstream in(path, std::ios::binary);
  if (!in.read(reinterpret_cast<char*>(bytes.data()), static_cast<std::streamsize>(bytes.size())))
    throw DataError(file + ": cannot read the file");
  if (bytes.size() < 128)
    throw DataError(file + ": not a readable MATLAB .mat file (" + std::to_string(bytes.size()) +
                    " bytes, shorter than the 128-byte header of a MATLAB 5.0 MAT-file)");
  bool swap = false;
  if (bytes[126] == 'I' && bytes[127] == 'M')
    swap = false;
  else if (bytes[126] == 'M' && bytes[127] == 'I')
    swap = true;
  else
    throw DataError(file +
                    ": not a readable MATLAB .mat file (no MATLAB 5.0 MAT-file header; MATLAB v4 files are not read)");
  const unsigned version = swap ? (bytes[124] << 8 | bytes[125]) : (bytes[125] << 8 | bytes[124]);
  if (version == 0x0200)
    throw DataError(file +
                    ": is a MATLAB v7.3 (HDF5) MAT-file; LASA files are read as MATLAB v5 files only "
                    "(in MATLAB: save(file, 'demos', 'dt', '-v7'))");
  if (version != 0x0100)
    throw DataError(file + ": not a readable MATLAB .mat file (header version " + std::to_string(version) +
                    ", a MATLAB 5.0 MAT-file has 256)");
  Walker walker(file, limits, swap);
  const Bytes whole{bytes.data(), bytes.size()};
  std::size_t off = 128;
  std::uint64_t inflated_total = 0;
  for (int index = 1; off < bytes.size(); ++index) {
    const std::string where = "variable " + std::to_string(index) + " (at byte " + std::to_string(off) + ")";
    if (bytes.size() - off < 8)
      walker.fail(where, "is cut short: " + std::to_string(bytes.size() - off) + " bytes remain for an 8-byte tag");
    const std::uint32_t type = walker.word(bytes.data() + off);
    const std::uint64_t n = walker.word(bytes.data() + off + 4);
    if (type != kMatrix && type != kCompressed)
      walker.fail(where, "is a data element of tag type " + std::to_string(type) +
                             " where a variable (miMATRIX or miCOMPRESSED) belongs");
    if (n > bytes.size() - off - 8)
      walker.fail(where, "declares " + std::to_string(n) + " bytes but the file has " +
                             std::to_string(bytes.size() - off - 8) + " after its tag");
    if (type == kMatrix) {
      if (n < 8 || n % 8 != 0)
        walker.fail(where, "declares " + std::to_string(n) + " bytes; a variable is a positive multiple of 8");
      walker.variable(whole, off + 8, n, where);
    } else {
      const std::uint64_t left = limits.max_inflated_bytes - inflated_total;
      const std::string too_much =
          left < limits.max_variable_bytes
              ? "inflates to more than the " + std::to_string(left) + " bytes left of the " +
                    bytes_text(limits.max_inflated_bytes) +
                    " the file's compressed variables may inflate to together (a LASA file: under 1 MiB)"
              : "inflates to more than the " + bytes_text(limits.max_variable_bytes) +
                    " a variable may take (a LASA file's variables inflate to under 1 MiB)";
      const std::vector<unsigned char> inflated =
          inflate_variable(walker, bytes.data() + off + 8, static_cast<std::size_t>(n),
                           std::min(left, limits.max_variable_bytes), where, too_much);
      inflated_total += inflated.size();
      const Bytes inner{inflated.data(), inflated.size()};
      if (inflated.size() < 8 || walker.word(inflated.data()) != kMatrix)
        walker.fail(where, "inflates to " + std::to_string(inflated.size()) + " bytes that do not start an miMATRIX");
      const std::uint64_t m = walker.word(inflated.data() + 4);
      if (m < 8 || m % 8 != 0 || m > inflated.size() - 8)
        walker.fail(where, "declares " + std::to_string(m) + " bytes inside its compressed data, which inflates to " +
                               std::to_string(inflated.size()) + " bytes");
      walker.variable(inner, 8, m, where);
    }
    off += 8 + static_cast<std::size_t>(n);
  }
}

}  // namespace inklearn::host
