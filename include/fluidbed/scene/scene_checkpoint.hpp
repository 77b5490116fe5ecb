// Checkpoints of whole scenes (DemEngine, CoupledScene, or any type with save_state/load_state
// members) through io::CheckpointWriter/Reader: a header naming the format, the scene kind and a
// free tag, then the scene's own records. Loading into a scene built with the same recipe and
// configuration restores every bit the next step reads, so N steps, save, load into a fresh
// scene, M steps gives the same bits as N + M steps without stopping (same thread count).
// Tested in tests/physics/restart_test.cpp; the sound_wave_bed driver's --restart uses it.
#pragma once

#include <fluidbed/io/checkpoint.hpp>
#include <fluidbed/particles/particle_store.hpp>

#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace fluidbed::scene {

inline constexpr const char* scene_checkpoint_format = "fluidbed scene checkpoint v1";

namespace detail {

// CoupledScene has gas(), DemEngine has not: the kind is recorded so a DEM checkpoint is never
// loaded into a coupled scene (or the reverse) with a confusing record-name error.
template <class Scene, class = void>
struct has_gas : std::false_type {};
template <class Scene>
struct has_gas<Scene, std::void_t<decltype(std::declval<const Scene&>().gas())>> : std::true_type {};

template <class Scene>
constexpr const char* scene_kind() {
  return has_gas<Scene>::value ? "coupled" : "dem";
}

inline void write_text(io::CheckpointWriter& out, const std::string& name, const std::string& text) {
  out.write(name, std::vector<char>(text.begin(), text.end()));
}
inline std::string read_text(io::CheckpointReader& in, const std::string& name) {
  std::vector<char> chars;
  in.read(name, chars);
  return std::string(chars.begin(), chars.end());
}

}  // namespace detail

// What a checkpoint's header says.
struct CheckpointHeader {
  std::string format, kind, tag;
};

// Reads the header records and checks the format; leaves `in` at the scene's records.
inline CheckpointHeader read_checkpoint_header(io::CheckpointReader& in, const std::string& path) {
  CheckpointHeader h;
  h.format = detail::read_text(in, "scene.format");
  if (h.format != scene_checkpoint_format)
    throw io::CheckpointError("'" + path + "' is a '" + h.format + "', expected a '" + scene_checkpoint_format + "'");
  h.kind = detail::read_text(in, "scene.kind");
  h.tag = detail::read_text(in, "scene.tag");
  return h;
}
inline CheckpointHeader read_checkpoint_header(const std::string& path) {
  io::CheckpointReader in(path);
  return read_checkpoint_header(in, path);
}

// True when `path` opens as a scene checkpoint (false for any other file, including the plain
// particle checkpoints of the examples); never throws.
inline bool is_scene_checkpoint(const std::string& path) {
  try {
    read_checkpoint_header(path);
    return true;
  } catch (const std::exception&) {
    return false;
  }
}

// Writes the scene between two steps. `tag` is free text (e.g. the stage that just ended).
template <class Scene>
void save_checkpoint(const Scene& scene, const std::string& path, const std::string& tag = "") {
  io::CheckpointWriter out(path);
  detail::write_text(out, "scene.format", scene_checkpoint_format);
  detail::write_text(out, "scene.kind", detail::scene_kind<Scene>());
  detail::write_text(out, "scene.tag", tag);
  scene.save_state(out);
  out.close();
}

// Restores a scene saved by save_checkpoint into `scene`, which must have been built with the
// same recipe, configuration and particle count (e.g. from checkpoint_particles(path)).
// Returns the header (its tag). Throws io::CheckpointError for a file of another format or kind,
// InvalidParameter when the scene does not match the checkpoint.
template <class Scene>
CheckpointHeader load_checkpoint(Scene& scene, const std::string& path) {
  io::CheckpointReader in(path);
  CheckpointHeader h = read_checkpoint_header(in, path);
  if (h.kind != detail::scene_kind<Scene>())
    throw io::CheckpointError("'" + path + "' holds a '" + h.kind + "' scene, not a '" + detail::scene_kind<Scene>() + "' one");
  scene.load_state(in);
  return h;
}

// The particles of a checkpoint (a DemEngine's and a CoupledScene's both start with them), to
// build the scene that load_checkpoint() then completes. `Engine` is the DemEngine type.
template <class Engine>
particles::ParticleStore checkpoint_particles(const std::string& path) {
  io::CheckpointReader in(path);
  read_checkpoint_header(in, path);
  return Engine::read_particles(in);
}

}  // namespace fluidbed::scene
