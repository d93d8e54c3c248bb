// The pipeline facade moved to core/sim/pipeline.h (check, compile, load); this header stays
// for the includes of work in progress and will go.
#pragma once

#include "core/sim/pipeline.h"
