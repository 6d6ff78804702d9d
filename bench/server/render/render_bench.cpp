// Render + JPEG encode per frame at 640x480 on both backends (target <= 5 ms), for our robot
// Mistral (primitives, posed by forward kinematics at half-sitting, in the carry scene with
// footprints, force arrows and a CoM plan) and for the 35 JVRC-1 COLLADA meshes (8,733 triangles).
// CPU time is the whole process's (llvmpipe rasterises on its own threads), which stays
// meaningful when other work shares the machine; wall time is the latency seen alone.
#include <benchmark/benchmark.h>

#include <filesystem>

#include "control/model/data.hpp"
#include "control/model/kinematics.hpp"
#include "control/model/robot_description.hpp"
#include "server/render/jpeg.hpp"
#include "server/render/renderer.hpp"
#include "server/render/scene_drawer.hpp"

namespace {

using namespace corniche;

// A snapshot of Mistral standing at half-sitting with two loaded feet and a plan.
render::DrawList mistral_scene() {
  auto robot = std::make_shared<const model::RobotDescription>(
      model::loadRobotDescription(model::defaultRobotPath(CORNICHE_SOURCE_DIR)));
  model::Data data(robot->model);
  model::forwardKinematics(robot->model, data, robot->q_half_sitting);
  core::Snapshot s;
  auto layout = std::make_shared<core::RobotLayout>();
  for (std::size_t i = 0; i < robot->model.bodies.size(); ++i) {
    layout->link_names.push_back(robot->model.bodies[i].name);
    scene::Pose p;
    p.position = data.X_world_body[i].p;
    p.orientation = Eigen::Quaterniond(data.X_world_body[i].R);
    s.link_poses.push_back(p);
  }
  s.layout = layout;
  auto sc = std::make_shared<scene::Scene>();
  scene::Terrain ground;
  ground.kind = scene::TerrainKind::Plane;
  sc->terrain.push_back(ground);
  scene::Object box;
  box.size = {0.3, 0.3, 0.3};
  box.pose.position = {0.5, 0, 0.9};
  sc->objects.push_back(box);
  s.scene = sc;
  auto seq = std::make_shared<core::StanceSequenceView>();
  for (int i = 0; i < 6; ++i) {
    scene::Stance st;
    for (int side : {-1, 1}) {
      scene::Contact c;
      c.robot_surface = robot->contacts.at(side < 0 ? 0 : 1 % robot->contacts.size()).name;
      c.pose.position = {0.2 * i, 0.1 * side, 0};
      st.contacts.push_back(c);
    }
    seq->stances.push_back(st);
    seq->status.push_back(i == 0 ? core::StanceStatus::Active : core::StanceStatus::Future);
  }
  seq->active = 0;
  s.stances = seq;
  for (int side : {-1, 1}) {
    core::ContactWrench w;
    w.force = {0, 0, 300};
    w.pose.position = {0, 0.1 * side, 0};
    s.contacts.push_back(w);
  }
  auto plan = std::make_shared<core::PlanView>();
  for (int k = 0; k < 200; ++k) {
    core::PlanSample p;
    p.com = {0.005 * k, 0.03 * std::sin(0.1 * k), 0.8};
    plan->samples.push_back(p);
  }
  s.plan = plan;
  render::SceneDrawer drawer(robot);
  render::DrawList list;
  drawer.fill(s, list);
  return list;
}

render::DrawList jvrc_meshes() {
  render::DrawList list;
  const std::filesystem::path dir = CORNICHE_SHARED_DIR "/robots/jvrc1/meshes";
  if (!std::filesystem::exists(dir)) return list;
  int i = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    if (e.path().extension() != ".dae") continue;
    render::Shape s;
    s.kind = render::ShapeKind::Mesh;
    s.mesh = std::make_shared<const render::MeshData>(render::load_mesh(e.path()));
    s.X_world_shape.translation() =
        Eigen::Vector3f(0.25f * (i % 6) - 0.6f, 0.25f * (i / 6) - 0.6f, 0.8f);
    list.shapes.push_back(s);
    ++i;
  }
  render::Shape ground;
  ground.size = {30, 30, 0.02f};
  ground.checker = true;
  list.shapes.push_back(ground);
  return list;
}

void run(benchmark::State& state, render::Backend backend, const render::DrawList& list,
         bool encode) {
  if (list.shapes.empty()) {
    state.SkipWithError("scene not available");
    return;
  }
  auto r = render::make_renderer(backend, 640, 480);
  render::JpegEncoder jpeg;
  std::vector<std::uint8_t> out;
  render::Camera cam;
  r->render(list, cam);  // uploads meshes once, outside the timed loop
  for (auto _ : state) {
    cam.orbit(0.01f, 0.0f);  // a different view every frame
    const render::Image& img = r->render(list, cam);
    if (encode) jpeg.encode(img, 80, out);
    benchmark::DoNotOptimize(out.data());
  }
  state.counters["jpeg_bytes"] = static_cast<double>(out.size());
  state.SetLabel(r->gl_info());
}

void BM_RenderEncode_Mistral(benchmark::State& state, render::Backend backend) {
  static const render::DrawList list = mistral_scene();
  run(state, backend, list, true);
}
void BM_RenderOnly_Mistral(benchmark::State& state, render::Backend backend) {
  static const render::DrawList list = mistral_scene();
  run(state, backend, list, false);
}
void BM_RenderEncode_JvrcMeshes(benchmark::State& state, render::Backend backend) {
  static const render::DrawList list = jvrc_meshes();
  run(state, backend, list, true);
}

void BM_EncodeOnly(benchmark::State& state) {
  static const render::DrawList list = mistral_scene();
  auto r = render::make_renderer(render::Backend::OSMesa, 640, 480);
  const render::Image img = r->render(list, render::Camera{});
  render::JpegEncoder jpeg;
  std::vector<std::uint8_t> out;
  for (auto _ : state) {
    jpeg.encode(img, 80, out);
    benchmark::DoNotOptimize(out.data());
  }
}

BENCHMARK_CAPTURE(BM_RenderEncode_Mistral, osmesa, render::Backend::OSMesa)
    ->MeasureProcessCPUTime()->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_RenderEncode_Mistral, egl, render::Backend::Egl)
    ->MeasureProcessCPUTime()->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_RenderOnly_Mistral, osmesa, render::Backend::OSMesa)
    ->MeasureProcessCPUTime()->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_RenderOnly_Mistral, egl, render::Backend::Egl)->MeasureProcessCPUTime()->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_RenderEncode_JvrcMeshes, osmesa, render::Backend::OSMesa)
    ->MeasureProcessCPUTime()->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_RenderEncode_JvrcMeshes, egl, render::Backend::Egl)
    ->MeasureProcessCPUTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_EncodeOnly)->MeasureProcessCPUTime()->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
