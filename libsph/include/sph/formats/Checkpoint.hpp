// Checkpoint files: the binary container of a run's state, and the directory that keeps the newest K of them.
//
// Layout (all integers little-endian; doubles as their IEEE-754 bits, so a value read back is bit-identical):
//   magic            8 bytes  "SPHCKPT\n"
//   header block     label "header": format version (u32), libsph version (string), configuration hash (u32,
//                    CRC-32 of the canonical configuration text, sph/case/RunIdentity.hpp), plugin names (u32
//                    count + strings)
//   blocks           each: label (u32 length + bytes), payload length (u64), payload, CRC-32 (u32) of
//                    label length + label + payload length + payload (zlib's crc32)
//   end marker       a block labelled "end" whose payload is the number of blocks before it (u64)
// A string is a u32 length and its bytes. Nothing may follow the end marker.
//
// writeCheckpoint writes <path>.tmp, fsyncs it, renames it to <path> and fsyncs the directory, so after a
// crash or kill -9 at any moment <path> is either the old complete file or the new complete one.
// readCheckpoint verifies the magic, the format version, every checksum and the end marker, and throws a
// one-line UserError naming the file and the first thing wrong ("block 'particles': checksum mismatch").
#pragma once
#include "sph/core/Error.hpp"
#include "sph/core/ParticleCloud.hpp"

#include <Eigen/Core>

#include <cstdint>
#include <iosfwd>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace sph {

inline constexpr std::uint32_t kCheckpointFormatVersion = 1;

// CRC-32 (zlib) of a byte string.
std::uint32_t crc32Of(std::string_view bytes);

struct CheckpointHeader {
  std::uint32_t formatVersion = kCheckpointFormatVersion;
  std::string libsphVersion;            // SPH_VERSION_STRING of the writer
  std::uint32_t configurationHash = 0;  // crc32Of(canonical configuration text)
  std::vector<std::string> plugins;     // "MODEL=library file name" of every model the run uses
};

// Appends typed values to a block payload.
class ByteWriter {
public:
  ByteWriter& u32(std::uint32_t v);
  ByteWriter& u64(std::uint64_t v);
  ByteWriter& i64(std::int64_t v) { return u64(std::uint64_t(v)); }
  ByteWriter& f64(double v);
  ByteWriter& str(std::string_view s);
  ByteWriter& f64s(const double* p, std::size_t n); // n values, no count
  ByteWriter& vec(const Eigen::VectorXd& v);        // count + values
  const std::string& bytes() const { return bytes_; }
  std::string take() { return std::move(bytes_); }

private:
  std::string bytes_;
};

// Reads typed values back from a payload; reading past its end throws UserError("<what>: truncated").
class ByteReader {
public:
  ByteReader(std::string_view bytes, std::string what) : bytes_(bytes), what_(std::move(what)) {}
  std::uint32_t u32();
  std::uint64_t u64();
  std::int64_t i64() { return std::int64_t(u64()); }
  double f64();
  std::string str();
  void f64s(double* p, std::size_t n);
  Eigen::VectorXd vec();
  // Throws UserError("<what>: <message>") (for content checks by the caller).
  [[noreturn]] void fail(const std::string& message) const;
  void expectEnd() const; // trailing bytes are an error
  std::size_t remaining() const { return bytes_.size() - pos_; }

private:
  std::string_view take(std::size_t n);
  std::string_view bytes_;
  std::size_t pos_ = 0;
  std::string what_;
};

struct Checkpoint {
  CheckpointHeader header;
  std::vector<std::pair<std::string, std::string>> blocks; // label, payload (labels "header" and "end" reserved)

  void add(std::string label, std::string payload) { blocks.emplace_back(std::move(label), std::move(payload)); }
  bool has(const std::string& label) const;
  // The payload of a block; a missing block throws UserError naming `source` (the file) and the label.
  const std::string& block(const std::string& label, const std::string& source = "checkpoint") const;
};

// A particle cloud as a block payload: dimension, count, positions, volumes, markers and every named scalar
// and vector field, bit for bit. decodeParticles checks the dimension and that nothing is left over.
template <int D> std::string encodeParticles(const ParticleCloud<D>& cloud);
template <int D> ParticleCloud<D> decodeParticles(std::string_view payload, const std::string& source);

// Serialise / parse the whole file (as bytes).
std::string encodeCheckpoint(const Checkpoint& c);
Checkpoint decodeCheckpoint(std::string_view bytes, const std::string& source);

// Durable atomic write (tmp, fsync, rename, fsync of the directory); throws UserError naming the path.
void writeCheckpoint(const std::string& path, const Checkpoint& c);
Checkpoint readCheckpoint(const std::string& path);

// <dir>/<step, 9 digits>.ckpt: write() adds one and removes all but the newest `keep`; newestValid() is the
// newest one that reads back intact, older ones being tried when newer ones are corrupt.
class CheckpointDirectory {
public:
  CheckpointDirectory(std::string dir, int keep);

  // Returns the path written. Leftover *.ckpt.tmp files (from a killed writer) are removed too, and so are the
  // pieces of checkpoints no longer kept.
  std::string write(long step, const Checkpoint& c);
  // A decomposed run's checkpoint is one piece per rank, <dir>/<step>.pieces/<rank>.ckpt (its own particles),
  // written by every rank before rank 0 writes <dir>/<step>.ckpt with the rest and the number of pieces.
  std::string writePiece(long step, int rank, const Checkpoint& c);
  std::string piecePath(const std::string& checkpoint, int rank) const; // of the checkpoint at `checkpoint`
  void remove(const std::string& checkpoint) const;                      // a checkpoint and its pieces
  std::vector<std::string> list() const; // paths, oldest (lowest step) first
  // Newest intact checkpoint and its path; each corrupt newer one is reported on `log` in one line. Throws a
  // UserError when there is none.
  std::pair<std::string, Checkpoint> newestValid(std::ostream& log) const;
  const std::string& directory() const { return dir_; }
  int keep() const { return keep_; }

private:
  std::string dir_;
  int keep_;
};

// The particles of checkpoint `ck`, read from `path` in `dir`: its block "particles", or a decomposed run's pieces
// one after another (each particle with its globalIndex; a piece of another run is refused).
template <int D>
ParticleCloud<D> checkpointParticles(const CheckpointDirectory& dir, const std::string& path, const Checkpoint& ck);

} // namespace sph
