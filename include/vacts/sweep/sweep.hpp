#pragma once
// The batch engine behind `vacts sweep` (model.md sections 8-9; docs/sweep.md), one header per
// concept: shards (shard.hpp), the row engine (row_engine.hpp), the run with its sink, checkpoints
// and MPI transport (run.hpp), and the metadata (metadata.hpp).

#include "vacts/sweep/metadata.hpp"
#include "vacts/sweep/row_engine.hpp"
#include "vacts/sweep/run.hpp"
#include "vacts/sweep/shard.hpp"
