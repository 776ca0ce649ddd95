#include "engine/checkpoint.h"

#include <zlib.h>

#include "engine/state_stream.h"
#include "wetgran/support/fnv1a.h"

namespace wetgran::engine {
namespace {

constexpr std::size_t kCrcBytes = 4;
// Magic, format and the CRC: no checkpoint is shorter.
constexpr std::size_t kMinBytes = kCheckpointMagic.size() + sizeof(std::uint32_t) + kCrcBytes;

std::uint32_t crc_of(std::string_view bytes) {
  return static_cast<std::uint32_t>(
      crc32_z(crc32_z(0L, Z_NULL, 0), reinterpret_cast<const Bytef*>(bytes.data()), bytes.size()));
}

[[noreturn]] void refuse(const std::string& why) { throw CheckpointError("checkpoint refused: " + why); }

}  // namespace

std::string seal_checkpoint(const RunSpec& spec, const CheckpointHistory& history,
                            const std::function<void(StateWriter&)>& write_state, std::size_t state_size_hint) {
  const std::string run = canonical_string(spec);
  StateWriter w;
  w.reserve(kMinBytes + 72 + run.size() + history.continued_from.size() + 8 * history.resumed_at_steps.size() +
            state_size_hint);
  w.append(kCheckpointMagic);  // the magic has no length prefix
  w.put(kCheckpointFormat);
  w.put(std::string_view(kEngineVersion));
  w.put(std::string_view(run));
  w.put(history.resumed_at_steps);
  w.put(history.cpu_seconds);
  w.put(history.wall_seconds);
  w.put(std::string_view(history.continued_from));
  const std::size_t length_at = w.size();
  w.put<std::uint64_t>(0);
  write_state(w);
  w.put_at<std::uint64_t>(length_at, w.size() - length_at - sizeof(std::uint64_t));
  w.put(crc_of(w.bytes()));
  return w.take();
}

std::string seal_checkpoint(const RunSpec& spec, const CheckpointHistory& history, std::string_view state) {
  return seal_checkpoint(spec, history, [&](StateWriter& w) { w.append(state); }, state.size());
}

OpenedCheckpoint open_checkpoint(const RunSpec& spec, std::string_view bytes) {
  if (bytes.empty()) refuse("it is empty");
  if (bytes.substr(0, kCheckpointMagic.size()) != kCheckpointMagic.substr(0, bytes.size()))
    refuse("not a wetgran checkpoint (its first bytes are not the checkpoint magic)");
  if (bytes.size() < kMinBytes)
    refuse("truncated: " + std::to_string(bytes.size()) + " bytes, shorter than any checkpoint");
  const std::string_view body = bytes.substr(0, bytes.size() - kCrcBytes);
  StateReader tail(bytes.substr(body.size()));
  if (tail.get<std::uint32_t>() != crc_of(body))
    refuse("checksum mismatch: the file is corrupt or truncated (" + std::to_string(bytes.size()) + " bytes)");

  // Past the checksum every byte is as written; the checks below are about whose checkpoint it is.
  StateReader r(body.substr(kCheckpointMagic.size()));
  const auto format = r.get<std::uint32_t>();
  if (format != kCheckpointFormat)
    refuse("checkpoint format " + std::to_string(format) + ", this engine reads format " +
           std::to_string(kCheckpointFormat));
  std::string engine_version, run;
  r.get(engine_version);
  if (engine_version != kEngineVersion)
    refuse("written by engine " + engine_version + ", this is engine " + kEngineVersion);
  r.get(run);
  const std::string expected = canonical_string(spec);
  if (run != expected)
    refuse("it belongs to another run (parameters hash " + support::fnv1a_hex(run) + ", this run's " +
           support::fnv1a_hex(expected) + ")");
  OpenedCheckpoint c;
  r.get(c.history.resumed_at_steps);
  r.get(c.history.cpu_seconds);
  r.get(c.history.wall_seconds);
  r.get(c.history.continued_from);
  const auto state_size = r.get<std::uint64_t>();
  if (state_size != r.left()) refuse("its state length does not match its size");
  c.state = body.substr(body.size() - state_size);
  return c;
}

}  // namespace wetgran::engine
