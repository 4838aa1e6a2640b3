#!/usr/bin/env bash
# The include rules of CONTRIBUTING.md ("Modules and who may include whom"), checked on every #include of every
# source file of a module. The build already hides the headers of modules a target does not link
# (build/include/<module>); this adds the rules on third-party libraries and the params-only exceptions.
#   tests/include_rules/check.sh [SOURCE_ROOT]     exit 0: no violation; 1: violations listed
set -euo pipefail
root=${1:-$(cd "$(dirname "$0")/../.." && pwd)}

# module directory ; forbidden #include pattern (Perl regex on the included name) ; why
rules=(
  "src/core;^(control|physics|scene|store|run|campaign|paper|render|app)/;core depends on nothing of gso"
  "src/core;^(GL/|osmesa|opencv2/|Simbody|simbody/|SimTK|yaml-cpp/|CLI/);core uses only Eigen and the standard library"
  "src/control;^(physics|scene|store|run|campaign|paper|render|app)/;the controller sees only numbers"
  "src/control;^(GL/|osmesa|opencv2/|Simbody|simbody/|SimTK);the controller never includes physics, GL or OpenCV"
  "src/physics;^(control|scene|store|run|campaign|paper|render|app)/;physics knows no controller, scene or renderer"
  "src/physics;^(GL/|osmesa|opencv2/);physics never includes GL or OpenCV"
  "src/scene;^(Simbody|simbody/|SimTK|GL/|osmesa|opencv2/);scene never includes Simbody, GL or OpenCV"
  "src/scene;^(store|run|campaign|paper|app)/;scene sits below the runs"
  "src/scene;^control/(?!params\.h);scene sees only control/params.h"
  "src/scene;^physics/(?!params\.h);scene sees only physics/params.h"
  "src/scene;^render/(?!render_params\.h);scene sees only render/render_params.h"
  "render;^(control|physics|scene|store|run|campaign|paper|app)/;the renderer draws SceneDescriptions only"
  "render;^(Simbody|simbody/|SimTK);the renderer never includes Simbody"
  "src/store;^(control|physics|render|run|campaign|paper|app)/;the store keeps records: it sees no robot, controller or renderer"
  "src/store;^(GL/|osmesa|opencv2/|Simbody|simbody/|SimTK|yaml-cpp/|CLI/);the store reads and writes files with the standard library, JSON and fmt"
  "src/run;^(campaign|paper|app)/;a run knows nothing of the campaigns and the paper built on it"
  "src/run;^physics/robot_probe\.h;a run starts a robot from its scene only: the probe is for tests and benchmarks"
  "src/app;^physics/robot_probe\.h;the program starts a robot from its scene only: the probe is for tests and benchmarks"
  "src/run;^(GL/|osmesa|GL\.h|opencv2/|libav);a run is filmed through render/'s interface, never through GL"
  "src/run;^render/(?!(video_api|video_module|video_writer|frame_renderer|overlay_data|golden_data|render_params|image)\.h);a run films through the video module (render/video_api.h), never the renderer itself"
  "src/app;^render/(?!(video_api|video_module|video_writer|frame_renderer|overlay_data|golden_data|render_params|image)\.h);the program loads the renderer as the video module (render/video_module.h), never links it"
  "src/app;^(GL/|osmesa|GL\.h|opencv2/|libav);the program draws nothing itself: filming is the video module's"
  "python;^render/(?!(video_api|video_module|video_writer|frame_renderer|overlay_data|golden_data|render_params|image)\.h);the Python module films through the video module (render/video_module.h)"
  "python;^(GL/|osmesa|GL\.h|opencv2/|libav);the Python module draws nothing itself: filming is the video module's"
  "src/paper;^render/;the paper films through run/"
  "src/campaign;^(paper|app)/;campaign never includes paper: batches and sweeps serve any experiment"
  "src/campaign;^(control|physics|render)/;a campaign runs scenes through run/, never robots or controllers itself"
  "src/campaign;^(GL/|osmesa|opencv2/|Simbody|simbody/|SimTK);a campaign draws nothing and simulates through run/"
  "src/paper;^app/;the paper sits below the command line"
  "src/paper;^(control|physics)/;the paper reads runs through store/ and run/, never the robot or the controller"
  "src/paper;^(GL/|osmesa|GL\.h|Simbody|simbody/|SimTK);the paper draws with gnuplot and films through run/"
)

status=0
for rule in "${rules[@]}"; do
  IFS=';' read -r dir pattern why <<<"$rule"
  [ -d "$root/$dir" ] || continue
  # file:line:included-name for every #include of the module, then the rule's pattern on the name.
  includes=$(grep -rnE --include='*.h' --include='*.cpp' --include='*.hpp' \
               '^[[:space:]]*#[[:space:]]*include[[:space:]]*[<"][^>"]+[>"]' "$root/$dir" |
             sed -E 's/^([^:]+:[0-9]+):[[:space:]]*#[[:space:]]*include[[:space:]]*[<"]([^>"]+)[>"].*/\1:\2/' || true)
  rc=0
  hits=$(grep -P -- "^[^:]+:[0-9]+:${pattern#^}" <<<"$includes") || rc=$?
  if [ $rc -eq 0 ]; then
    while IFS= read -r hit; do
      echo "${hit#"$root/"}: $why"
    done <<<"$hits"
    status=1
  elif [ $rc -ne 1 ]; then
    echo "include rules: bad pattern '$pattern'" >&2
    exit 2
  fi
done
if [ $status -eq 0 ]; then echo "include rules: no violation under $root"; fi
exit $status
