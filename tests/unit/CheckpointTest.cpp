// Checkpoint container: a round trip is bit-identical (NaN payloads, -0.0, denormals included); every
// truncation and every flipped byte of a file is a one-line UserError, never a crash or a silently wrong value;
// the directory keeps the newest K, removes leftovers of killed writers, and falls back past a corrupt newest one.
#include "sph/formats/Checkpoint.hpp"

#include "../support/UserErrorOf.hpp"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

using namespace sph;
using sph::test::userErrorOf;
namespace fs = std::filesystem;

namespace {

fs::path freshDir(const std::string& name) {
  fs::path d = fs::path(SPH_BINARY_DIR) / "test-tmp" / "CheckpointTest" / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

ParticleCloud<2> oddCloud() {
  ParticleCloud<2> c(5);
  for (Index i = 0; i < 5; ++i) {
    c.position(i, 0) = 1.0 / (3.0 + double(i));
    c.position(i, 1) = -std::exp(double(i)) / 7.0;
    c.volume[i] = std::sqrt(2.0) * double(i + 1);
    c.marker[size_t(i)] = int(i) - 2;
  }
  auto& p = c.scalar("pressure");
  p << -0.0, std::numeric_limits<double>::denorm_min(), std::bit_cast<double>(0x7ff8dead0000beefULL),
      std::numeric_limits<double>::infinity(), 1e308;
  auto& u = c.vector("velocity");
  for (Index i = 0; i < 5; ++i) u.row(i) << std::sin(double(i)), -std::cos(double(i)) / 3.0;
  return c;
}

Checkpoint sample() {
  Checkpoint c;
  c.header.libsphVersion = "9.8.7";
  c.header.configurationHash = 0xdeadbeef;
  c.header.plugins = {"A=liba.so", "B=libb.so"};
  c.add("particles", encodeParticles<2>(oddCloud()));
  c.add("solver", ByteWriter().f64(0.1).i64(-7).str("text").bytes());
  return c;
}

template <class M> bool bitEqual(const M& a, const M& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), size_t(a.size()) * sizeof(double)) == 0;
}

} // namespace

TEST(Checkpoint, RoundTripIsBitIdentical) {
  const Checkpoint c = sample();
  const std::string bytes = encodeCheckpoint(c);
  const Checkpoint d = decodeCheckpoint(bytes, "test");
  EXPECT_EQ(d.header.formatVersion, kCheckpointFormatVersion);
  EXPECT_EQ(d.header.libsphVersion, "9.8.7");
  EXPECT_EQ(d.header.configurationHash, 0xdeadbeefu);
  EXPECT_EQ(d.header.plugins, c.header.plugins);
  ASSERT_EQ(d.blocks.size(), 2u);
  EXPECT_EQ(d.blocks, c.blocks);
  const ParticleCloud<2> a = oddCloud(), b = decodeParticles<2>(d.block("particles"), "test");
  EXPECT_TRUE(bitEqual(a.position, b.position));
  EXPECT_TRUE(bitEqual(a.volume, b.volume));
  EXPECT_EQ(a.marker, b.marker);
  EXPECT_TRUE(bitEqual(a.scalar("pressure"), b.scalar("pressure")));
  EXPECT_TRUE(bitEqual(a.vector("velocity"), b.vector("velocity")));
  ByteReader r(d.block("solver"), "solver");
  EXPECT_EQ(std::bit_cast<std::uint64_t>(r.f64()), std::bit_cast<std::uint64_t>(0.1));
  EXPECT_EQ(r.i64(), -7);
  EXPECT_EQ(r.str(), "text");
  r.expectEnd();
  EXPECT_EQ(encodeCheckpoint(d), bytes); // and the encoding is a function of the content
}

TEST(Checkpoint, EveryTruncationIsAUserError) {
  const std::string bytes = encodeCheckpoint(sample());
  for (size_t n = 0; n < bytes.size(); ++n) {
    const std::string m = userErrorOf([&] { decodeCheckpoint(std::string_view(bytes).substr(0, n), "f"); });
    EXPECT_TRUE(contains(m, "f: ")) << n << ": " << m;
    EXPECT_EQ(m.find('\n'), std::string::npos) << m;
  }
}

TEST(Checkpoint, EveryFlippedByteIsAUserError) {
  const std::string bytes = encodeCheckpoint(sample());
  for (size_t k = 0; k < bytes.size(); ++k) {
    std::string b = bytes;
    b[k] = char(b[k] ^ 0x10);
    const std::string m = userErrorOf([&] { decodeCheckpoint(b, "f"); });
    EXPECT_FALSE(m.empty()) << k;
  }
}

TEST(Checkpoint, MessagesNameTheProblem) {
  const std::string bytes = encodeCheckpoint(sample());
  EXPECT_TRUE(contains(userErrorOf([&] { decodeCheckpoint("not a checkpoint", "f"); }), "f: not a libsph checkpoint (bad magic)"));
  std::string b = bytes;
  b[b.size() / 2] ^= 1; // inside the particles block
  EXPECT_TRUE(contains(userErrorOf([&] { decodeCheckpoint(b, "f"); }), "block 'particles': checksum mismatch"));
  EXPECT_TRUE(contains(userErrorOf([&] { decodeCheckpoint(bytes + "x", "f"); }), "after the end marker"));
  const size_t endMarker = 4 + 3 + 8 + 8 + 4; // label length, "end", payload length, block count, CRC
  EXPECT_TRUE(contains(userErrorOf([&] { decodeCheckpoint(bytes.substr(0, bytes.size() - endMarker), "f"); }), "no end marker"));
  Checkpoint v = sample();
  v.header.formatVersion = 99;
  EXPECT_TRUE(contains(userErrorOf([&] { decodeCheckpoint(encodeCheckpoint(v), "f"); }), "format version 99"));
  EXPECT_TRUE(contains(userErrorOf([&] { sample().block("nope", "f"); }), "f: no block 'nope'"));
  EXPECT_TRUE(contains(userErrorOf([&] { decodeParticles<3>(sample().block("particles"), "f"); }), "dimension 2, the case is 3D"));
  EXPECT_TRUE(contains(userErrorOf([] { readCheckpoint("/nonexistent/x.ckpt"); }), "cannot read checkpoint '/nonexistent/x.ckpt'"));
}

TEST(Checkpoint, WriteIsAtomicAndReadsBack) {
  const fs::path d = freshDir("atomic");
  const std::string path = (d / "a.ckpt").string();
  writeCheckpoint(path, sample());
  EXPECT_FALSE(fs::exists(path + ".tmp"));
  EXPECT_EQ(readCheckpoint(path).blocks, sample().blocks);
  EXPECT_TRUE(contains(userErrorOf([&] { writeCheckpoint((d / "missing" / "a.ckpt").string(), sample()); }),
                       "cannot write checkpoint"));
}

TEST(CheckpointDirectory, KeepsNewestAndRemovesLeftovers) {
  const fs::path d = freshDir("keep");
  CheckpointDirectory dir(d.string(), 2);
  std::ofstream(d / "000000005.ckpt.tmp") << "partial";
  for (long step : {10, 20, 30}) dir.write(step, sample());
  const auto all = dir.list();
  ASSERT_EQ(all.size(), 2u);
  EXPECT_EQ(fs::path(all[0]).filename(), "000000020.ckpt");
  EXPECT_EQ(fs::path(all[1]).filename(), "000000030.ckpt");
  EXPECT_FALSE(fs::exists(d / "000000005.ckpt.tmp"));
}

TEST(CheckpointDirectory, CorruptNewestFallsBackWithAMessage) {
  const fs::path d = freshDir("fallback");
  CheckpointDirectory dir(d.string(), 3);
  dir.write(1, sample());
  const std::string newest = dir.write(2, sample());
  {
    std::fstream f(newest, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(40);
    f.put('\x7f');
  }
  std::ostringstream log;
  const auto [path, ck] = dir.newestValid(log);
  EXPECT_EQ(fs::path(path).filename(), "000000001.ckpt");
  EXPECT_TRUE(contains(log.str(), "skipping checkpoint '" + newest + "'")) << log.str();
  fs::remove(path);
  EXPECT_TRUE(contains(userErrorOf([&] { dir.newestValid(log); }), "no readable checkpoint in"));
  fs::remove(newest);
  EXPECT_TRUE(contains(userErrorOf([&] { dir.newestValid(log); }), "no checkpoint in"));
}
