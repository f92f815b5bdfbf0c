#pragma once
// MAVLink v2 framing, written from the specification (mavlink.io/en/guide/serialization.html),
// without signing:
//
//   0xFD | len | incompat_flags | compat_flags | seq | sysid | compid | msgid (3 bytes, LE)
//        | payload (len bytes) | checksum (2 bytes, LE)
//
// checksum = CRC-16/MCRF4XX (the X.25 CRC of the spec: polynomial 0x1021 reflected, initial
// 0xFFFF, no final xor) over every byte after the magic 0xFD up to the end of the payload,
// then over the message's CRC_EXTRA byte. CRC_EXTRA is derived from the message definition
// (crcExtraFromDefinition) so that both ends agree on the field layout.
// Payload truncation (v2): trailing zero bytes are dropped when sending (the first byte
// is always kept, as the reference C library does); a receiver zero-fills a short payload
// to the message's full length, and ignores bytes beyond what it knows (newer extensions).
// vdock sends incompat_flags = compat_flags = 0. A received frame with any incompat flag
// (signing is the only one defined) is dropped: vdock cannot check a signature.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace vdock::mavlink {

inline constexpr uint8_t kMagicV2 = 0xFD;
inline constexpr uint8_t kMagicV1 = 0xFE;
inline constexpr size_t kHeaderLength = 10;  // magic .. msgid
inline constexpr size_t kChecksumLength = 2;
inline constexpr size_t kMaxPayload = 255;

// CRC-16/MCRF4XX accumulation of `n` bytes onto `crc` (start with 0xFFFF).
uint16_t crcAccumulate(const uint8_t* data, size_t n, uint16_t crc = 0xFFFF);
uint16_t crcAccumulate(uint8_t byte, uint16_t crc);

// One field of a message definition (message_definitions/v1.0/*.xml): the C type without
// the array suffix ("uint8_t", "float", "char"), the name, the array length (0: scalar),
// and whether it comes after the <extensions/> tag.
struct FieldDefinition {
  const char* type;
  const char* name;
  int array_length = 0;
  bool extension = false;
};

// Size in bytes of one element of a MAVLink base type; 0 for an unknown type.
int fieldTypeSize(const std::string& type);

// The order of the fields on the wire: base fields sorted by element size, largest first
// (stable: same-size fields keep their definition order), then the extension fields in
// definition order.
std::vector<FieldDefinition> wireOrder(const std::vector<FieldDefinition>& fields);

// CRC_EXTRA as the spec defines it: the CRC of "NAME " then, for each base field in wire
// order, "type " and "name " (and the array length as one byte for arrays); the low and
// high bytes xored. Extension fields do not enter it.
uint8_t crcExtraFromDefinition(const std::string& message_name,
                               const std::vector<FieldDefinition>& fields);

struct Frame {
  uint8_t sequence = 0;
  uint8_t system_id = 0;
  uint8_t component_id = 0;
  uint32_t message_id = 0;       // 24 bits
  std::vector<uint8_t> payload;  // as received (possibly truncated), or to send (full)
};

// The v2 frame for `frame` (its payload is truncated here), with the CRC_EXTRA of its
// message. Throws std::invalid_argument for a payload over 255 bytes or a message id over
// 24 bits (programming errors: every message vdock sends has a fixed size).
std::vector<uint8_t> encodeFrame(const Frame& frame, uint8_t crc_extra);

// Looks up a message's CRC_EXTRA; false when the message is unknown to the caller.
using CrcExtraLookup = bool (*)(uint32_t message_id, uint8_t* crc_extra);

// Byte-stream parser: feed bytes in any chunks (a UDP datagram, a serial read), take out the
// frames whose checksum is right. Bad checksums, unknown message ids (whose checksum cannot
// be checked), signed frames and v1 frames are counted and skipped; after a bad frame the
// parser resynchronises on the next magic byte, so a corrupt byte costs at most that frame.
class FrameParser {
 public:
  explicit FrameParser(CrcExtraLookup lookup);

  void push(const uint8_t* data, size_t n);
  // The next good frame, in arrival order; false when none is buffered.
  bool next(Frame* frame);

  struct Counters {
    uint64_t good = 0;
    uint64_t bad_checksum = 0;
    uint64_t unknown_message = 0;
    uint64_t signed_dropped = 0;
    uint64_t v1_skipped = 0;
  };
  const Counters& counters() const { return counters_; }

 private:
  void parse();
  CrcExtraLookup lookup_;
  std::vector<uint8_t> buffer_;
  std::vector<Frame> ready_;
  size_t ready_head_ = 0;
  Counters counters_;
};

// Lower-case hex of a byte string, no separators ("fd09...").
std::string toHex(const std::vector<uint8_t>& bytes);
// The bytes of a hex string; throws std::invalid_argument on an odd length or a non-hex digit.
std::vector<uint8_t> fromHex(const std::string& hex);

}  // namespace vdock::mavlink
