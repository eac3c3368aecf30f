#include "libsim/io/continuation.hpp"

#include <cstdint>
#include <variant>

#include "libsim/core/errors.hpp"
#include "libsim/core/format.hpp"

namespace granflow::sim {

Scene extended_scene(const RunData& finished, std::span<const std::string> sets) {
  const std::string& path = finished.path;
  if (finished.end == "failed")
    throw InputError("'" + path + "' is a failed run (" + finished.failure + "): it cannot be continued");
  if (finished.end.rfind("stopped", 0) == 0)
    throw InputError("'" + path + "' " + finished.end + ": a longer run stops there too; nothing to extend");
  if (finished.end != "completed")
    throw InputError("'" + path + "' is not finished (" + finished.end + "): resume it first, without --set");
  for (const std::string& s : sets)
    if (s.rfind("scene.t_end=", 0) != 0)
      throw InputError("--set " + s + ": extending a finished run changes only scene.t_end (a run with other keys is "
                       "another run: start it with [initial] from = " + path + ")");
  const Scene old = parse_recorded_scene(finished.scene_text, "'" + path + "'");
  Scene longer = parse_recorded_scene(finished.scene_text, "'" + path + "'", sets);
  if (!(longer.total_steps() > old.total_steps()))
    throw InputError("scene.t_end = " + format_number(longer.t_end) + " is not after the run's own t_end = " +
                     format_number(old.t_end) + ": nothing to extend");
  return longer;
}

void drop_end_only_sample(Run& run) {
  const Scene& sc = run.scene();
  const std::int64_t every = sc.every_steps(sc.energy_every), last = run.state().step;
  if (last % every == 0) return;  // the end fell on the cadence: a longer run samples it too
  const std::size_t k = sc.track.size();
  const auto arrays = run.checkpoint_arrays();
  for (const NamedArray& a : arrays)
    if (a.name == "energy/step") {
      const auto* steps = std::get<std::vector<std::int64_t>*>(a.ref);
      if (steps->empty() || steps->back() != last) return;  // no end-only sample
    }
  for (const NamedArray& a : arrays) {
    if (!a.name.starts_with("energy/")) continue;
    std::visit(
        [&](auto* v) {
          const std::size_t drop = a.name == "energy/E_tracked" ? k : 1;
          if (v->size() >= drop) v->resize(v->size() - drop);
        },
        a.ref);
  }
}

}  // namespace granflow::sim
