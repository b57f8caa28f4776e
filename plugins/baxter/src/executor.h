// What runs a robot trajectory: the interface lives in the shared vocabulary
// (pipe/vocab/executor.h) so that other plugins can provide backends; the planners and the
// evaluation only talk to pipeline::Executor.
#pragma once

#include <pipe/vocab/executor.h>
