// The FLIR (Directed Perception) PTU-D46/E46 ASCII protocol, as far as this project uses
// it, shared by the driver and the emulator.
//
// Commands are letters, optionally followed by a signed integer argument, terminated by a
// delimiter (space, CR or LF): "PP1000 " sets the absolute pan position in steps, "PP "
// queries it. The unit answers each command with one line ending in CR LF: "*" (success,
// followed by " <value>" for a query; verbose mode adds words before the value) or
// "! <message>" (error). With echo on (the power-up default, "EE"; "ED" turns it off) the
// command's characters are echoed before the reply, so a reply line is found from its first
// '*' or '!'. Commands used: PP/TP position, PO/TO offset, PS/TS speed, PA/TA
// acceleration, PN/PX/TN/TX limits (queries), PR/TR resolution in arc-seconds per step,
// E/EE/ED echo, F/FT/FV feedback, I/S immediate or slaved position execution, A await
// completion, H halt, R reset (to home), V version.
#pragma once

#include <optional>
#include <string>
#include <string_view>

namespace lookout::devices {

struct PtuReply {
  bool ok = false;     // '*' (true) or '!' (false)
  std::string text;    // what follows the marker, trimmed: a value, words, or the error
};

// Parses one reply line (without CR LF). nullopt when the line holds neither '*' nor '!'.
std::optional<PtuReply> ParsePtuReply(std::string_view line);

// The numeric value of a query reply: the last whitespace-separated token of `text`
// ("1000", or "Current pan position is 1000" in verbose mode). nullopt when not a number.
std::optional<double> PtuReplyValue(const std::string& text);

// Steps <-> radians for a resolution in arc-seconds per step.
double PtuStepsToRadians(double steps, double arcsec_per_step);
double PtuRadiansToSteps(double radians, double arcsec_per_step);

}  // namespace lookout::devices
