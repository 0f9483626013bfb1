// How the firmware examples print: every output line goes to a LineSink the caller provides
// (semihosting on the target, stdout in the host twins), so the experiments do no I/O.
#pragma once

namespace ilc::firmware {

// Receives one complete output line (ending in '\n'). Called synchronously; the text is only
// valid during the call.
using LineSink = void (*)(const char* line);

}  // namespace ilc::firmware
