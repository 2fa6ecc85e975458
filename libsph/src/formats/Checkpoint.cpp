// Checkpoint container and directory (see sph/formats/Checkpoint.hpp).
#include "sph/formats/Checkpoint.hpp"

#include <zlib.h>

#include <algorithm>
#include <bit>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fcntl.h>
#include <filesystem>
#include <fstream>
#include <ostream>
#include <sstream>
#include <sys/stat.h>
#include <unistd.h>

namespace fs = std::filesystem;

namespace sph {

static_assert(std::endian::native == std::endian::little, "checkpoint I/O assumes a little-endian host");

namespace {
constexpr std::string_view kMagic{"SPHCKPT\n", 8};
constexpr const char* kHeaderLabel = "header";
constexpr const char* kEndLabel = "end";
constexpr const char* kExtension = ".ckpt";
constexpr const char* kPieces = ".pieces"; // the folder of a decomposed run's checkpoint pieces

template <class T> void putRaw(std::string& out, T v) {
  char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  out.append(b, sizeof(T));
}

std::string errnoText() { return std::strerror(errno); }

// Write all of `bytes` to fd; false on error.
bool writeAll(int fd, std::string_view bytes) {
  while (!bytes.empty()) {
    const ssize_t w = ::write(fd, bytes.data(), bytes.size());
    if (w < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    bytes.remove_prefix(size_t(w));
  }
  return true;
}

void fsyncDirectory(const fs::path& dir) {
  const int fd = ::open(dir.empty() ? "." : dir.c_str(), O_RDONLY | O_DIRECTORY);
  if (fd < 0) return; // best effort: the rename itself has happened
  ::fsync(fd);
  ::close(fd);
}

// Block framing: label, payload length, payload, CRC-32 over all of them.
void appendBlock(std::string& out, std::string_view label, std::string_view payload) {
  std::string framed;
  putRaw(framed, std::uint32_t(label.size()));
  framed.append(label);
  putRaw(framed, std::uint64_t(payload.size()));
  framed.append(payload);
  out += framed;
  putRaw(out, crc32Of(framed));
}

std::string encodeHeader(const CheckpointHeader& h) {
  ByteWriter w;
  w.u32(h.formatVersion).str(h.libsphVersion).u32(h.configurationHash).u32(std::uint32_t(h.plugins.size()));
  for (const auto& p : h.plugins) w.str(p);
  return w.take();
}

long stepOfFile(const fs::path& p) {
  const std::string stem = p.stem().string();
  if (stem.empty() || !std::all_of(stem.begin(), stem.end(), [](char c) { return c >= '0' && c <= '9'; })) return -1;
  return std::stol(stem);
}
} // namespace

std::uint32_t crc32Of(std::string_view bytes) {
  uLong c = ::crc32(0L, Z_NULL, 0);
  while (!bytes.empty()) { // zlib takes a uInt length
    const uInt n = uInt(std::min<size_t>(bytes.size(), 1u << 30));
    c = ::crc32(c, reinterpret_cast<const Bytef*>(bytes.data()), n);
    bytes.remove_prefix(n);
  }
  return std::uint32_t(c);
}

// ---- ByteWriter / ByteReader --------------------------------------------------------------------------------
ByteWriter& ByteWriter::u32(std::uint32_t v) { putRaw(bytes_, v); return *this; }
ByteWriter& ByteWriter::u64(std::uint64_t v) { putRaw(bytes_, v); return *this; }
ByteWriter& ByteWriter::f64(double v) { putRaw(bytes_, v); return *this; }
ByteWriter& ByteWriter::str(std::string_view s) {
  u32(std::uint32_t(s.size()));
  bytes_.append(s);
  return *this;
}
ByteWriter& ByteWriter::f64s(const double* p, std::size_t n) {
  if (n > 0) bytes_.append(reinterpret_cast<const char*>(p), n * sizeof(double));
  return *this;
}
ByteWriter& ByteWriter::vec(const Eigen::VectorXd& v) {
  u64(std::uint64_t(v.size()));
  return f64s(v.data(), size_t(v.size()));
}

std::string_view ByteReader::take(std::size_t n) {
  if (n > remaining()) fail("truncated (" + std::to_string(n) + " bytes needed, " + std::to_string(remaining()) + " left)");
  const std::string_view s = bytes_.substr(pos_, n);
  pos_ += n;
  return s;
}
void ByteReader::fail(const std::string& message) const { throw UserError(what_ + ": " + message); }
std::uint32_t ByteReader::u32() {
  std::uint32_t v;
  std::memcpy(&v, take(sizeof v).data(), sizeof v);
  return v;
}
std::uint64_t ByteReader::u64() {
  std::uint64_t v;
  std::memcpy(&v, take(sizeof v).data(), sizeof v);
  return v;
}
double ByteReader::f64() {
  double v;
  std::memcpy(&v, take(sizeof v).data(), sizeof v);
  return v;
}
std::string ByteReader::str() {
  const std::uint32_t n = u32();
  return std::string(take(n));
}
void ByteReader::f64s(double* p, std::size_t n) {
  if (n > remaining() / sizeof(double)) fail("truncated (" + std::to_string(n) + " values expected)");
  if (n == 0) return; // (an empty vector's data may be null, which memcpy must not get)
  std::memcpy(p, take(n * sizeof(double)).data(), n * sizeof(double));
}
Eigen::VectorXd ByteReader::vec() {
  const std::uint64_t n = u64();
  if (n > remaining() / sizeof(double)) fail("truncated (a vector of " + std::to_string(n) + " values)");
  Eigen::VectorXd v(Eigen::Index(n), 1);
  f64s(v.data(), size_t(n));
  return v;
}
void ByteReader::expectEnd() const {
  if (remaining() != 0) fail(std::to_string(remaining()) + " unexpected trailing bytes");
}

// ---- Checkpoint ---------------------------------------------------------------------------------------------
bool Checkpoint::has(const std::string& label) const {
  return std::any_of(blocks.begin(), blocks.end(), [&](const auto& b) { return b.first == label; });
}

const std::string& Checkpoint::block(const std::string& label, const std::string& source) const {
  for (const auto& [l, p] : blocks)
    if (l == label) return p;
  throw UserError(source + ": no block '" + label + "'");
}

template <int D> std::string encodeParticles(const ParticleCloud<D>& cloud) {
  const Index n = cloud.size();
  ByteWriter w;
  w.u32(D).u64(std::uint64_t(n));
  w.f64s(cloud.position.data(), size_t(n * D)).f64s(cloud.volume.data(), size_t(n));
  for (int m : cloud.marker) w.u32(std::uint32_t(m));
  w.u32(std::uint32_t(cloud.scalars.size()));
  for (const auto& [name, f] : cloud.scalars) w.str(name).f64s(f.data(), size_t(n));
  w.u32(std::uint32_t(cloud.vectors.size()));
  for (const auto& [name, f] : cloud.vectors) w.str(name).f64s(f.data(), size_t(n * D));
  return w.take();
}

template <int D> ParticleCloud<D> decodeParticles(std::string_view payload, const std::string& source) {
  ByteReader r(payload, source + ": block 'particles'");
  const std::uint32_t dim = r.u32();
  if (dim != D) r.fail("dimension " + std::to_string(dim) + ", the case is " + std::to_string(D) + "D");
  const std::uint64_t n = r.u64();
  if (n > r.remaining() / (8 * (D + 1))) r.fail("particle count " + std::to_string(n) + " (corrupt)");
  ParticleCloud<D> c{Index(n)};
  r.f64s(c.position.data(), size_t(n) * D);
  r.f64s(c.volume.data(), size_t(n));
  for (auto& m : c.marker) m = int(r.u32());
  for (std::uint32_t k = 0, ns = r.u32(); k < ns; ++k) {
    const std::string name = r.str();
    r.f64s(c.scalar(name).data(), size_t(n));
  }
  for (std::uint32_t k = 0, nv = r.u32(); k < nv; ++k) {
    const std::string name = r.str();
    r.f64s(c.vector(name).data(), size_t(n) * D);
  }
  r.expectEnd();
  return c;
}

template std::string encodeParticles<2>(const ParticleCloud<2>&);
template std::string encodeParticles<3>(const ParticleCloud<3>&);
template ParticleCloud<2> decodeParticles<2>(std::string_view, const std::string&);
template ParticleCloud<3> decodeParticles<3>(std::string_view, const std::string&);

std::string encodeCheckpoint(const Checkpoint& c) {
  std::string out(kMagic);
  appendBlock(out, kHeaderLabel, encodeHeader(c.header));
  for (const auto& [label, payload] : c.blocks) {
    SPH_CHECK(label != kHeaderLabel && label != kEndLabel, "reserved checkpoint block label '" << label << "'");
    appendBlock(out, label, payload);
  }
  appendBlock(out, kEndLabel, ByteWriter().u64(c.blocks.size()).bytes());
  return out;
}

Checkpoint decodeCheckpoint(std::string_view bytes, const std::string& source) {
  if (bytes.size() < kMagic.size() || bytes.substr(0, kMagic.size()) != kMagic)
    throw UserError(source + ": not a libsph checkpoint (bad magic)");
  const std::string_view body = bytes.substr(kMagic.size());
  ByteReader r(body, source);
  Checkpoint c;
  for (size_t index = 0;; ++index) {
    const size_t start = body.size() - r.remaining();
    if (r.remaining() == 0) r.fail("no end marker (truncated file)");
    const std::uint32_t labelLength = r.u32();
    if (labelLength == 0 || labelLength > 256) r.fail("block " + std::to_string(index) + ": bad label length (corrupt)");
    if (labelLength > r.remaining()) r.fail("block " + std::to_string(index) + ": truncated");
    const std::string label(body.substr(start + 4, labelLength));
    ByteReader rest(body.substr(start + 4 + labelLength), source + ": block '" + label + "'");
    const std::uint64_t payloadLength = rest.u64();
    if (payloadLength > rest.remaining() || rest.remaining() - payloadLength < 4)
      rest.fail("truncated (" + std::to_string(payloadLength) + " payload bytes announced, " +
                std::to_string(rest.remaining()) + " left)");
    const size_t framedLength = 4 + labelLength + 8 + size_t(payloadLength);
    const std::string_view framed = body.substr(start, framedLength);
    const std::string_view payload = framed.substr(4 + labelLength + 8);
    std::uint32_t stored;
    std::memcpy(&stored, body.data() + start + framedLength, 4);
    if (stored != crc32Of(framed)) rest.fail("checksum mismatch (corrupt)");
    r = ByteReader(body.substr(start + framedLength + 4), source);

    if (index == 0) {
      if (label != kHeaderLabel) throw UserError(source + ": first block is '" + label + "', not the header");
      ByteReader h(payload, source + ": header");
      c.header.formatVersion = h.u32();
      if (c.header.formatVersion != kCheckpointFormatVersion)
        h.fail("format version " + std::to_string(c.header.formatVersion) + ", this libsph reads version " +
               std::to_string(kCheckpointFormatVersion));
      c.header.libsphVersion = h.str();
      c.header.configurationHash = h.u32();
      const std::uint32_t n = h.u32();
      if (n > h.remaining() / 4) h.fail("corrupt plugin list");
      for (std::uint32_t k = 0; k < n; ++k) c.header.plugins.push_back(h.str());
      h.expectEnd();
    } else if (label == kEndLabel) {
      ByteReader e(payload, source + ": end marker");
      if (e.u64() != c.blocks.size()) e.fail("block count does not match (corrupt)");
      e.expectEnd();
      if (r.remaining() != 0) r.fail(std::to_string(r.remaining()) + " bytes after the end marker");
      return c;
    } else {
      if (label == kHeaderLabel) throw UserError(source + ": second header block (corrupt)");
      c.blocks.emplace_back(label, std::string(payload));
    }
  }
}

void writeCheckpoint(const std::string& path, const Checkpoint& c) {
  const std::string bytes = encodeCheckpoint(c);
  const std::string tmp = path + ".tmp";
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw UserError("cannot write checkpoint '" + tmp + "': " + errnoText());
  const bool ok = writeAll(fd, bytes) && ::fsync(fd) == 0;
  const std::string why = ok ? std::string() : errnoText();
  if (::close(fd) != 0 || !ok) {
    ::unlink(tmp.c_str());
    throw UserError("cannot write checkpoint '" + tmp + "': " + (why.empty() ? errnoText() : why));
  }
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    const std::string e = errnoText();
    ::unlink(tmp.c_str());
    throw UserError("cannot rename '" + tmp + "' to '" + path + "': " + e);
  }
  fsyncDirectory(fs::path(path).parent_path());
}

Checkpoint readCheckpoint(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw UserError("cannot read checkpoint '" + path + "': no such file");
  std::ostringstream s;
  s << f.rdbuf();
  if (f.bad()) throw UserError("cannot read checkpoint '" + path + "': read error");
  return decodeCheckpoint(s.view(), "checkpoint '" + path + "'");
}

// ---- CheckpointDirectory ------------------------------------------------------------------------------------
CheckpointDirectory::CheckpointDirectory(std::string dir, int keep) : dir_(std::move(dir)), keep_(std::max(keep, 1)) {}

std::vector<std::string> CheckpointDirectory::list() const {
  std::vector<std::pair<long, std::string>> found;
  std::error_code ec;
  if (fs::is_directory(dir_, ec))
    for (const auto& e : fs::directory_iterator(dir_, ec))
      if (e.path().extension() == kExtension && stepOfFile(e.path()) >= 0)
        found.emplace_back(stepOfFile(e.path()), e.path().string());
  std::sort(found.begin(), found.end());
  std::vector<std::string> paths;
  for (auto& [s, p] : found) paths.push_back(std::move(p));
  return paths;
}

std::string CheckpointDirectory::write(long step, const Checkpoint& c) {
  std::error_code ec;
  fs::create_directories(dir_, ec);
  if (ec) throw UserError("cannot create directory '" + dir_ + "': " + ec.message());
  char name[32];
  std::snprintf(name, sizeof name, "%09ld%s", step, kExtension);
  const std::string path = (fs::path(dir_) / name).string();
  writeCheckpoint(path, c);
  // Only after the new one is in place: drop the oldest beyond `keep`, and leftovers of killed writers.
  const auto all = list();
  for (size_t k = 0; k + size_t(keep_) < all.size(); ++k) remove(all[k]);
  for (const auto& e : fs::directory_iterator(dir_, ec)) {
    if (e.path().string().ends_with(std::string(kExtension) + ".tmp")) fs::remove(e.path(), ec);
    // pieces without their checkpoint: of one removed above, or of a run killed before rank 0 wrote it
    if (e.path().extension() == kPieces && !fs::exists(fs::path(dir_) / (e.path().stem().string() + kExtension), ec) &&
        e.path().stem() != fs::path(path).stem())
      fs::remove_all(e.path(), ec);
  }
  return path;
}

std::string CheckpointDirectory::writePiece(long step, int rank, const Checkpoint& c) {
  char name[32];
  std::snprintf(name, sizeof name, "%09ld%s", step, kPieces);
  const fs::path pieces = fs::path(dir_) / name;
  std::error_code ec;
  fs::create_directories(pieces, ec);
  if (ec) throw UserError("cannot create directory '" + pieces.string() + "': " + ec.message());
  const std::string path = (pieces / (std::to_string(rank) + kExtension)).string();
  writeCheckpoint(path, c);
  return path;
}

std::string CheckpointDirectory::piecePath(const std::string& checkpoint, int rank) const {
  const fs::path p(checkpoint);
  return (p.parent_path() / (p.stem().string() + kPieces) / (std::to_string(rank) + kExtension)).string();
}

void CheckpointDirectory::remove(const std::string& checkpoint) const {
  std::error_code ec;
  fs::remove(checkpoint, ec);
  const fs::path p(checkpoint);
  fs::remove_all(p.parent_path() / (p.stem().string() + kPieces), ec);
}

std::pair<std::string, Checkpoint> CheckpointDirectory::newestValid(std::ostream& log) const {
  const auto all = list();
  for (auto it = all.rbegin(); it != all.rend(); ++it) {
    try {
      return {*it, readCheckpoint(*it)};
    } catch (const UserError& e) {
      log << "restart: skipping " << e.what() << "\n";
    }
  }
  throw UserError("no " + std::string(all.empty() ? "" : "readable ") + "checkpoint in '" + dir_ + "'",
                  all.empty() ? "a run writes one at its end, on a stop request and every controlDict.checkpoint.interval"
                              : "every checkpoint there is corrupt");
}

template <int D>
ParticleCloud<D> checkpointParticles(const CheckpointDirectory& dir, const std::string& path, const Checkpoint& ck) {
  const std::string source = "checkpoint '" + path + "'";
  if (!ck.has("pieces")) return decodeParticles<D>(ck.block("particles", source), source);
  ByteReader r(ck.block("pieces", source), source + ": block 'pieces'");
  const std::uint32_t pieces = r.u32();
  r.expectEnd();
  ParticleCloud<D> all;
  for (std::uint32_t q = 0; q < pieces; ++q) {
    const std::string piece = dir.piecePath(path, int(q));
    const Checkpoint part = readCheckpoint(piece);
    if (part.header.configurationHash != ck.header.configurationHash)
      throw UserError("checkpoint piece '" + piece + "' belongs to another run than '" + path + "'");
    const ParticleCloud<D> p = decodeParticles<D>(part.block("particles", "checkpoint piece '" + piece + "'"), piece);
    if (q == 0) all = p;
    else all.append(p);
  }
  return all;
}
template ParticleCloud<2> checkpointParticles<2>(const CheckpointDirectory&, const std::string&, const Checkpoint&);
template ParticleCloud<3> checkpointParticles<3>(const CheckpointDirectory&, const std::string&, const Checkpoint&);

} // namespace sph
