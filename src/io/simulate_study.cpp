// `vacts simulate` as one library call (see simulate_study.hpp).
#include "vacts/io/simulate_study.hpp"

#include <memory>
#include <stdexcept>

namespace vacts::io {

SimulateOutcome simulate_study(const study::Study& st) {
  const sim::Options opt = study::simulate_spec(st);
  std::unique_ptr<sim::Simulation> simulation;
  try {
    simulation = std::make_unique<sim::Simulation>(st.system, opt);
  } catch (const std::invalid_argument& e) {
    throw study::Error(study::Location{st.file, 0, 0}, "simulate", e.what());
  }
  const bool rigid = st.system.payload.type == model::PayloadType::rigid;
  SimulateOutcome out{{}, {}, TrajectoryWriter(st.system.n(), st.system.m(), rigid), rigid};
  out.summary = simulation->run([&out](const sim::Row& r) { out.trajectory.add(r); });
  out.summary_json = summary_json({st.file, st.sha256, rigid}, opt, out.summary);
  return out;
}

}  // namespace vacts::io
