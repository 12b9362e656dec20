# The unity groups of the library's sources (cmake/ScenetreeBuild.cmake,
# scenetree_unity), paths relative to lib/: files whose file-local names do
# not clash. lib/CMakeLists.txt compiles each library by them, and the
# playground's WebAssembly build (viewer/playground/) all of them at once.
set(SCENETREE_UNITY_CORE
  GROUP scenetree/core/geometry.cpp scenetree/core/point_query.cpp scenetree/core/scene.cpp
    scenetree/core/tree_model.cpp scenetree/scenegraph/evaluation.cpp
    scenetree/structures/box_bvh.cpp scenetree/structures/bvh.cpp
    scenetree/structures/leaf_visit.cpp
  GROUP scenetree/core/volumes.cpp scenetree/scenegraph/scenegraph.cpp
    scenetree/structures/kdtree.cpp scenetree/structures/quadtree.cpp scenetree/trace/captions.cpp
    scenetree/trace/trace.cpp
  GROUP scenetree/structures/bsp.cpp scenetree/structures/grid.cpp)
set(SCENETREE_UNITY_IO
  GROUP scenetree/io/exercise_io.cpp scenetree/io/json_io.cpp scenetree/io/json_reader.cpp
    scenetree/io/scenegraph_io.cpp scenetree/io/volumes_io.cpp)
set(SCENETREE_UNITY_DRAW
  GROUP scenetree/render/canvas.cpp scenetree/render/frame.cpp scenetree/render/scene_view.cpp
    scenetree/render/theme.cpp scenetree/render/tree_view.cpp
  GROUP scenetree/render/scenegraph_view.cpp scenetree/render/walk_view.cpp
  GROUP scenetree/render/display_list.cpp scenetree/render/sheet.cpp scenetree/render/sheet_page.cpp
    scenetree/render/volumes_view.cpp)
set(SCENETREE_UNITY_RENDER
  GROUP scenetree/render/cairo_backend.cpp scenetree/render/files.cpp)
set(SCENETREE_UNITY_GRADE
  GROUP scenetree/grade/figures.cpp scenetree/grade/grade.cpp scenetree/grade/report.cpp
    scenetree/grade/scenegraph_notation.cpp scenetree/grade/steps.cpp scenetree/grade/structures.cpp
    scenetree/grade/traversal.cpp scenetree/grade/variants.cpp
  GROUP scenetree/grade/bvh_build.cpp scenetree/grade/lms.cpp scenetree/grade/scenegraph_grade.cpp
    scenetree/grade/subdivision_build.cpp scenetree/grade/volumes_submission.cpp
  GROUP scenetree/grade/point_query.cpp scenetree/grade/sheets.cpp scenetree/grade/submission.cpp
    scenetree/grade/volumes_grade.cpp)
