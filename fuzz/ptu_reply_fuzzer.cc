// FLIR PTU replies (detect/devices/ptu_protocol.h), one line at a time as the driver
// reads them (CR LF stripped).
#include <string>

#include "detect/devices/ptu_protocol.h"
#include "fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace lookout::devices;
  const std::string_view text = lookout::fuzz::AsText(data, size);
  if (const auto reply = ParsePtuReply(text)) (void)PtuReplyValue(reply->text);
  (void)PtuReplyValue(std::string(text));
  return 0;
}
