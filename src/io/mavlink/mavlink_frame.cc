#include "io/mavlink/mavlink_frame.h"

#include <algorithm>
#include <stdexcept>

namespace vdock::mavlink {

uint16_t crcAccumulate(uint8_t byte, uint16_t crc) {
  // The spec's crc_accumulate (CRC-16/MCRF4XX, one byte at a time).
  uint8_t tmp = byte ^ static_cast<uint8_t>(crc & 0xFF);
  tmp ^= static_cast<uint8_t>(tmp << 4);
  return static_cast<uint16_t>((crc >> 8) ^ (tmp << 8) ^ (tmp << 3) ^ (tmp >> 4));
}

uint16_t crcAccumulate(const uint8_t* data, size_t n, uint16_t crc) {
  for (size_t i = 0; i < n; ++i) crc = crcAccumulate(data[i], crc);
  return crc;
}

int fieldTypeSize(const std::string& type) {
  if (type == "char" || type == "int8_t" || type == "uint8_t") return 1;
  if (type == "int16_t" || type == "uint16_t") return 2;
  if (type == "int32_t" || type == "uint32_t" || type == "float") return 4;
  if (type == "int64_t" || type == "uint64_t" || type == "double") return 8;
  return 0;
}

std::vector<FieldDefinition> wireOrder(const std::vector<FieldDefinition>& fields) {
  std::vector<FieldDefinition> base, extensions;
  for (const FieldDefinition& f : fields) (f.extension ? extensions : base).push_back(f);
  std::stable_sort(base.begin(), base.end(), [](const auto& a, const auto& b) {
    return fieldTypeSize(a.type) > fieldTypeSize(b.type);
  });
  base.insert(base.end(), extensions.begin(), extensions.end());
  return base;
}

uint8_t crcExtraFromDefinition(const std::string& message_name,
                               const std::vector<FieldDefinition>& fields) {
  auto addText = [](const std::string& s, uint16_t crc) {
    crc = crcAccumulate(reinterpret_cast<const uint8_t*>(s.data()), s.size(), crc);
    return crcAccumulate(static_cast<uint8_t>(' '), crc);
  };
  uint16_t crc = addText(message_name, 0xFFFF);
  for (const FieldDefinition& f : wireOrder(fields)) {
    if (f.extension) continue;
    crc = addText(f.type, crc);
    crc = addText(f.name, crc);
    if (f.array_length > 0) crc = crcAccumulate(static_cast<uint8_t>(f.array_length), crc);
  }
  return static_cast<uint8_t>((crc & 0xFF) ^ (crc >> 8));
}

std::vector<uint8_t> encodeFrame(const Frame& frame, uint8_t crc_extra) {
  if (frame.payload.size() > kMaxPayload)
    throw std::invalid_argument("mavlink: payload over 255 bytes");
  if (frame.message_id > 0xFFFFFF) throw std::invalid_argument("mavlink: message id over 24 bits");
  size_t length = frame.payload.size();
  while (length > 1 && frame.payload[length - 1] == 0) --length;  // v2 truncation
  std::vector<uint8_t> out;
  out.reserve(kHeaderLength + length + kChecksumLength);
  out.push_back(kMagicV2);
  out.push_back(static_cast<uint8_t>(length));
  out.push_back(0);  // incompat_flags: no signing
  out.push_back(0);  // compat_flags
  out.push_back(frame.sequence);
  out.push_back(frame.system_id);
  out.push_back(frame.component_id);
  out.push_back(static_cast<uint8_t>(frame.message_id & 0xFF));
  out.push_back(static_cast<uint8_t>((frame.message_id >> 8) & 0xFF));
  out.push_back(static_cast<uint8_t>((frame.message_id >> 16) & 0xFF));
  out.insert(out.end(), frame.payload.begin(), frame.payload.begin() + length);
  uint16_t crc = crcAccumulate(out.data() + 1, out.size() - 1);
  crc = crcAccumulate(crc_extra, crc);
  out.push_back(static_cast<uint8_t>(crc & 0xFF));
  out.push_back(static_cast<uint8_t>(crc >> 8));
  return out;
}

FrameParser::FrameParser(CrcExtraLookup lookup) : lookup_(lookup) {}

void FrameParser::push(const uint8_t* data, size_t n) {
  buffer_.insert(buffer_.end(), data, data + n);
  parse();
}

bool FrameParser::next(Frame* frame) {
  if (ready_head_ >= ready_.size()) {
    ready_.clear();
    ready_head_ = 0;
    return false;
  }
  *frame = std::move(ready_[ready_head_++]);
  return true;
}

void FrameParser::parse() {
  size_t pos = 0;
  while (true) {
    // Resynchronise on the next magic byte.
    while (pos < buffer_.size() && buffer_[pos] != kMagicV2 && buffer_[pos] != kMagicV1) ++pos;
    if (pos + 2 > buffer_.size()) break;
    const size_t len = buffer_[pos + 1];
    if (buffer_[pos] == kMagicV1) {
      // v1: magic, len, seq, sys, comp, msgid, payload, crc (len + 8 bytes). Skipped whole
      // when it is all here; a false magic inside other data only costs a resync.
      const size_t total = len + 8;
      if (pos + total > buffer_.size()) break;
      ++counters_.v1_skipped;
      pos += total;
      continue;
    }
    if (pos + kHeaderLength > buffer_.size()) break;
    const uint8_t incompat = buffer_[pos + 2];
    const size_t signature = (incompat & 0x01) ? 13 : 0;
    const size_t total = kHeaderLength + len + kChecksumLength + signature;
    if (pos + total > buffer_.size()) break;
    const uint8_t* p = buffer_.data() + pos;
    const uint32_t id = p[7] | (p[8] << 8) | (static_cast<uint32_t>(p[9]) << 16);
    uint8_t crc_extra = 0;
    if (!lookup_(id, &crc_extra)) {
      ++counters_.unknown_message;
      ++pos;  // cannot check it: it may be a false magic inside other data
      continue;
    }
    uint16_t crc = crcAccumulate(p + 1, kHeaderLength - 1 + len);
    crc = crcAccumulate(crc_extra, crc);
    const uint16_t sent = p[kHeaderLength + len] | (p[kHeaderLength + len + 1] << 8);
    if (crc != sent) {
      ++counters_.bad_checksum;
      ++pos;
      continue;
    }
    if (incompat != 0) {
      ++counters_.signed_dropped;
      pos += total;
      continue;
    }
    Frame f;
    f.sequence = p[4];
    f.system_id = p[5];
    f.component_id = p[6];
    f.message_id = id;
    f.payload.assign(p + kHeaderLength, p + kHeaderLength + len);
    ready_.push_back(std::move(f));
    ++counters_.good;
    pos += total;
  }
  // What stays is shorter than one frame (the loop only stops on an incomplete one).
  buffer_.erase(buffer_.begin(), buffer_.begin() + std::min(pos, buffer_.size()));
}

std::string toHex(const std::vector<uint8_t>& bytes) {
  static const char* digits = "0123456789abcdef";
  std::string s;
  s.reserve(bytes.size() * 2);
  for (uint8_t b : bytes) {
    s.push_back(digits[b >> 4]);
    s.push_back(digits[b & 0xF]);
  }
  return s;
}

std::vector<uint8_t> fromHex(const std::string& hex) {
  if (hex.size() % 2 != 0) throw std::invalid_argument("hex string of odd length");
  auto nibble = [](char c) -> int {
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    throw std::invalid_argument(std::string("not a hex digit: '") + c + "'");
  };
  std::vector<uint8_t> out(hex.size() / 2);
  for (size_t i = 0; i < out.size(); ++i)
    out[i] = static_cast<uint8_t>(nibble(hex[2 * i]) << 4 | nibble(hex[2 * i + 1]));
  return out;
}

}  // namespace vdock::mavlink
