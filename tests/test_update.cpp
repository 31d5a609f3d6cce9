// Structures updated in place (Accel::updatable, `lsbench update`): after every move, an
// updated N-tree answers bit for bit as the brute force on the moved scene, and its counting
// line space holds exactly the counts and bits a set-up of the updated tree computes.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <string>
#include <tuple>
#include <vector>

#include "baselines/bruteforce_accel.h"
#include "core/error.h"
#include "harness/commands/commands.h"
#include "harness/registry.h"
#include "harness/results_csv.h"
#include "harness/scene_motion.h"
#include "linespace/linespace_builder.h"
#include "linespace/mask_atlas.h"
#include "linespace/ntree_builder.h"
#include "linespace/ntree_update.h"
#include "tests/support/bit_exact.h"
#include "tests/support/lsbench_process.h"
#include "tests/support/results_rows.h"
#include "tests/support/temp_files.h"
#include "tests/support/test_scenes.h"

namespace lsb {
namespace {

using namespace lsb::testing;

/// Triangles with their own corners, shared-vertex meshes and spheres: a move deforms some
/// triangles (a vertex of the band shared with one outside) and translates others.
std::vector<Scene> scenes() {
    Scene meshes = icosphere(3, Vec3(-0.3f, 0.1f, 0.0f), 0.5f);
    append(meshes, subdivided_cube(4, Vec3(0.2f, -0.6f, -0.2f), Vec3(0.7f, 0.4f, 0.3f)));
    return {mixed_scene(7), finalized(meshes, "meshes"), random_spheres(5, 80, 0.1f)};
}

std::vector<Ray> rays_for(const Scene& scene) {
    std::vector<Ray> rays = random_rays(11, 1500);
    const std::vector<Ray> aimed = aimed_rays(scene, 12, 1500);
    rays.insert(rays.end(), aimed.begin(), aimed.end());
    return rays;
}

TEST(Update, UpdatedNTreesAnswerAsTheBruteForceAfterEveryMove) {
    for (Scene scene : scenes()) {
        const std::vector<Ray> rays = rays_for(scene);
        for (const char* text : {"linespace:N=4,d=3,leaf=2,count=1", "linespace:N=7,d=2,leaf=8,count=1",
                                 "ntree:N=3,d=3,leaf=2,dense=1"}) {
            for (double fraction : {0.05, 0.4, 1.0}) {
                Scene s = scene;  // the structure keeps a pointer to it: one copy per structure
                const SceneMotion motion = select_motion(s, fraction);
                std::unique_ptr<Accel> accel = make_accel(parse_accel_spec(text));
                BuildOptions options;
                options.room = motion_room(s, motion);
                accel->build(s, options);
                ASSERT_TRUE(accel->updatable()) << text;
                for (int step = 1; step <= 3; ++step) {
                    accel->remove(motion.prims);
                    apply_motion(s, motion, step);
                    accel->insert(motion.prims);
                    const std::string what = s.name + " " + text + " moving " + std::to_string(fraction) + ", step " +
                                             std::to_string(step);
                    EXPECT_GT(expect_matches_bruteforce(*accel, s, rays, what), 100) << what;
                }
            }
        }
    }
}

/// What the root of `tree` reaches: inner nodes, and primitive references in leaves (holes
/// left out).
struct ReachedShape {
    std::uint64_t inner_nodes = 0, refs = 0;
};
ReachedShape reached(const NTree& tree, std::uint32_t node = 0) {
    ReachedShape shape{1, 0};
    for (std::uint32_t cell = 0; cell < tree.cells_per_node(); ++cell) {
        if (!NTree::is_occupied(tree.occupancy_of(node), cell)) continue;
        const NTreeChild c = tree.children[tree.slot_of(tree.nodes[node], tree.occupancy_of(node), cell)];
        if (c.count == kInnerChild) {
            const ReachedShape below = reached(tree, c.first);
            shape.inner_nodes += below.inner_nodes, shape.refs += below.refs;
        } else {
            for (std::uint64_t s = c.first; s < std::uint64_t(c.first) + c.count; ++s) shape.refs += tree.prim_ids[s] != kNoHit;
        }
    }
    return shape;
}

TEST(Update, TheTreeKeepsTheShapeAndTheMemoryOfARebuild) {
    // Leaves split when they pass the threshold and inner nodes merge back when they fall to it,
    // as a build decides; the ids are compacted once a fifth of them is slack, and nodes no
    // record reaches are reused. So after any number of steps the tree a rebuild makes is the
    // one the root reaches, and the bytes stay within 1.3x of it.
    for (const auto& [n, d, leaf] : {std::tuple{4, 3, 2u}, std::tuple{3, 4, 6u}}) {
        std::uint64_t shapes_seen = 0;  // steps that changed how many inner nodes there are
        for (const Scene& scene : scenes()) {
            for (double fraction : {0.1, 0.3, 1.0}) {
                Scene s = scene;
                const SceneMotion motion = select_motion(s, fraction);
                NTreeBuildConfig config;
                config.n = n, config.max_depth = d, config.max_leaf_prims = leaf, config.dense = true;
                config.room = motion_room(s, motion);
                NTree tree = build_ntree(s, config);
                const MaskAtlas atlas(n);
                LineSpaces spaces = build_line_spaces(tree, atlas);
                LineSpaceCounts counts(tree, atlas);
                TreeUpdate update{tree, s, &spaces, &counts, &atlas};
                std::uint64_t last_nodes = reached(tree).inner_nodes;
                for (int step = 1; step <= 12; ++step) {
                    remove_primitives(update, motion.prims);
                    apply_motion(s, motion, step);
                    insert_primitives(update, motion.prims);
                    const NTree rebuilt = build_ntree(s, config);
                    const ReachedShape now = reached(tree), fresh = reached(rebuilt);
                    const std::string what = s.name + " N=" + std::to_string(n) + " leaf=" + std::to_string(leaf) +
                                             " moving " + std::to_string(fraction) + ", step " + std::to_string(step);
                    EXPECT_EQ(now.inner_nodes, fresh.inner_nodes) << what;
                    EXPECT_EQ(now.refs, fresh.refs) << what;
                    EXPECT_LE(double(tree.bytes()), 1.3 * double(rebuilt.bytes())) << what;
                    // Line spaces and counts are per inner node: reachable or not, within 1.3x too.
                    EXPECT_LE(double(tree.nodes.size()), 1.3 * double(fresh.inner_nodes)) << what;
                    shapes_seen += now.inner_nodes != last_nodes;
                    last_nodes = now.inner_nodes;
                }
            }
        }
        EXPECT_GT(shapes_seen, 0u) << "N=" << n << ": no step split or merged a node: the test tests nothing";
    }
}

TEST(Update, TheMovedScenesAreNotTheOriginalOnes) {
    // Otherwise the test above would compare a tree with the scene it was built over.
    for (Scene scene : scenes()) {
        const std::vector<Ray> rays = rays_for(scene);
        auto before = make_bruteforce_accel();
        before->build(scene, {});
        const Answers original = trace_answers(*before, rays);
        const SceneMotion motion = select_motion(scene, 0.4);
        apply_motion(scene, motion, 1);
        auto after = make_bruteforce_accel();
        after->build(scene, {});
        const Answers moved = trace_answers(*after, rays);
        int changed = 0;
        for (std::size_t i = 0; i < rays.size(); ++i)
            changed += original.hits[i].prim != moved.hits[i].prim || !same_bits(original.hits[i].t, moved.hits[i].t);
        EXPECT_GT(changed, 50) << scene.name;
    }
}

/// Every node's counts and bits against a set-up of the tree as it now is.
void expect_counts_of_the_tree(const NTree& tree, const MaskAtlas& atlas, const LineSpaces& spaces,
                               const LineSpaceCounts& counts, const std::string& what) {
    const LineSpaces fresh = build_line_spaces(tree, atlas);
    EXPECT_TRUE(fresh.bits == spaces.bits) << what;
    const LineSpaceCounts fresh_counts(tree, atlas);
    std::uint64_t differ = 0;
    for (std::uint32_t node = 0; node < tree.nodes.size(); ++node)
        for (std::uint32_t shaft = 0; shaft < shaft_count(tree.n); ++shaft)
            differ += fresh_counts.count(node, shaft) != counts.count(node, shaft);
    EXPECT_EQ(differ, 0u) << what;
}

// The counts by their definition, a bit test per occupied child and shaft, against the word-at-
// a-time set-up (both widths, and odd N, whose last word is partly lanes of another node).
TEST(Update, ACountIsHowManyOccupiedChildrenTouchTheShaft) {
    for (const int n : {3, 4, 7}) {
        Scene scene = mixed_scene(7);
        NTreeBuildConfig config;
        config.n = n, config.max_depth = 2, config.max_leaf_prims = 3, config.dense = true;
        const NTree tree = build_ntree(scene, config);
        const MaskAtlas atlas(n);
        const LineSpaceCounts counts(tree, atlas);
        std::uint64_t differ = 0;
        std::uint32_t most = 0;
        for (std::uint32_t node = 0; node < tree.nodes.size(); ++node)
            for (std::uint32_t shaft = 0; shaft < shaft_count(n); ++shaft) {
                std::uint32_t want = 0;
                for (std::uint32_t cell = 0; cell < tree.cells_per_node(); ++cell)
                    want += NTree::is_occupied(tree.occupancy_of(node), cell) && (atlas.mask(cell)[shaft / 64] >> (shaft % 64) & 1u);
                differ += counts.count(node, shaft) != want;
                most = std::max(most, want);
            }
        EXPECT_EQ(differ, 0u) << "N=" << n;
        EXPECT_GE(most, 4u) << "N=" << n << ": no shaft touches several children, the test tests little";
    }
}

/// The mixed scene's dense N=4, d=3, leaf=2 tree with its counting line space, set up afresh.
struct CountedTree {
    Scene scene = mixed_scene(9);
    NTreeBuildConfig config = [] {
        NTreeBuildConfig c;
        c.n = 4, c.max_depth = 3, c.max_leaf_prims = 2, c.dense = true;
        return c;
    }();
    NTree tree = build_ntree(scene, config);
    MaskAtlas atlas{config.n};
    LineSpaces spaces = build_line_spaces(tree, atlas);
    LineSpaceCounts counts{tree, atlas};
};

// A tree that shrinks (most primitives taken out, then none put back) gives back the nodes no
// record reaches: no more than 1.25x the nodes it reaches, counts and bits renumbered with them
// and still those of a fresh set-up; grown again, it has a rebuild's inner nodes. (fuzz_update
// found the nodes of a shrunk tree at 3x a rebuild's bytes.)
TEST(Update, AShrinkingTreeGivesItsUnreachableNodesBack) {
    CountedTree t;
    TreeUpdate update{t.tree, t.scene, &t.spaces, &t.counts, &t.atlas};
    const std::size_t nodes_before = t.tree.nodes.size();
    std::vector<std::uint32_t> most;
    for (std::uint32_t p = 0; p < t.scene.prim_count(); ++p)
        if (p % 10 != 0) most.push_back(p);
    remove_primitives(update, most);
    insert_primitives(update, {});
    EXPECT_LE(double(t.tree.nodes.size()), 1.25 * double(reached(t.tree).inner_nodes));
    EXPECT_LT(2 * t.tree.nodes.size(), nodes_before) << "the tree did not shrink: the test tests nothing";
    expect_counts_of_the_tree(t.tree, t.atlas, t.spaces, t.counts, "shrunk");
    insert_primitives(update, most);
    expect_counts_of_the_tree(t.tree, t.atlas, t.spaces, t.counts, "grown again");
    EXPECT_EQ(reached(t.tree).inner_nodes, reached(build_ntree(t.scene, t.config)).inner_nodes);
}

// Both ways an update is driven: each half on its own (counted at once), and a move's two
// halves with the merges and the counts kept from the removal to the insert's end.
TEST(Update, CountsAndBitsAreThoseOfTheUpdatedTree) {
    for (const bool as_moves : {false, true}) {
        SCOPED_TRACE(as_moves ? "moves" : "halves");
        CountedTree t;
        EXPECT_EQ(t.counts.width(), 1);  // 64 children fit a byte
        PendingMerges pending;
        TreeUpdate update{t.tree, t.scene, &t.spaces, &t.counts, &t.atlas, as_moves ? &pending : nullptr};
        const SceneMotion motion = select_motion(t.scene, 0.3);
        for (int step = 1; step <= 4; ++step) {
            const std::vector<std::uint64_t> before = t.spaces.bits;
            remove_primitives(update, motion.prims);
            apply_motion(t.scene, motion, step);
            insert_primitives(update, motion.prims);
            EXPECT_FALSE(before == t.spaces.bits) << "step " << step << " changed no shaft: the test tests nothing";
            expect_counts_of_the_tree(t.tree, t.atlas, t.spaces, t.counts, "step " + std::to_string(step));
        }

        // Everything out: every count and bit 0, nothing hit; everything back: the brute force's answers.
        std::vector<std::uint32_t> all(t.scene.prim_count());
        for (std::uint32_t p = 0; p < t.scene.prim_count(); ++p) all[p] = p;
        update.pending = nullptr;  // the emptied tree is looked at before anything comes back
        remove_primitives(update, all);
        EXPECT_TRUE(std::all_of(t.spaces.bits.begin(), t.spaces.bits.end(), [](auto w) { return w == 0; }));
        expect_counts_of_the_tree(t.tree, t.atlas, t.spaces, t.counts, "emptied");
        insert_primitives(update, all);
        expect_counts_of_the_tree(t.tree, t.atlas, t.spaces, t.counts, "refilled");
    }
}

TEST(Update, WideNodesCountInTwoBytes) {
    Scene scene = mixed_scene(4);
    NTreeBuildConfig config;
    config.n = 7, config.max_depth = 2, config.max_leaf_prims = 4, config.dense = true;
    NTree tree = build_ntree(scene, config);
    const MaskAtlas atlas(config.n);
    LineSpaces spaces = build_line_spaces(tree, atlas);
    LineSpaceCounts counts(tree, atlas);
    EXPECT_EQ(counts.width(), 2);  // 343 children
    TreeUpdate update{tree, scene, &spaces, &counts, &atlas};
    const SceneMotion motion = select_motion(scene, 0.5);
    for (int step = 1; step <= 2; ++step) {
        remove_primitives(update, motion.prims);
        apply_motion(scene, motion, step);
        insert_primitives(update, motion.prims);
        expect_counts_of_the_tree(tree, atlas, spaces, counts, "step " + std::to_string(step));
    }
}

TEST(Update, APrimitiveMovedOutOfTheRootBoxAsksForARebuild) {
    Scene scene = mixed_scene(2);
    std::unique_ptr<Accel> accel = make_accel(parse_accel_spec("linespace:N=4,d=2,count=1"));
    accel->build(scene, {});
    const std::uint32_t moved[] = {0};
    accel->remove(moved);
    for (int k = 0; k < 3; ++k) scene.vertices[scene.indices[k]].x += 100.0f;
    scene.finalize();
    try {
        accel->insert(moved);
        FAIL() << "no error";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("build the structure again"), std::string::npos) << e.what();
    }
}

TEST(Update, OnlyTheUpdatingStructuresUpdate) {
    for (const char* text : {"ntree:N=4,d=2", "linespace:N=4,d=2", "grid", "octree", "embree", "bruteforce"}) {
        std::unique_ptr<Accel> accel = make_accel(parse_accel_spec(text));
        EXPECT_FALSE(accel->updatable()) << text;
        const std::uint32_t prims[] = {0};
        EXPECT_THROW(accel->remove(prims), std::logic_error) << text;
    }
    for (const char* text : {"linespace:N=4,d=2,count=1", "ntree:N=4,d=2,dense=1", "embree:refit=1"})
        EXPECT_TRUE(make_accel(parse_accel_spec(text))->updatable()) << text;
    for (const char* text : {"linespace:N=4,d=2,count=1,share=50", "linespace:N=4,d=2,count=1,mode=table",
                             "linespace:N=4,d=2,count=1,approx=2"})
        EXPECT_THROW(make_accel(parse_accel_spec(text)), InputError) << text;
}

TEST(SceneMotion, MovesTheBandNearestTheMiddleUntilTheFractionIsReached) {
    const Scene scene = finalized(subdivided_cube(8, Vec3(-2.0f, -0.5f, -0.5f), Vec3(2.0f, 0.5f, 0.5f)), "long cube");
    for (double fraction : {0.01, 0.1, 0.5, 1.0}) {
        const SceneMotion m = select_motion(scene, fraction);
        EXPECT_EQ(m.axis, 0);
        EXPECT_FLOAT_EQ(m.offset, 0.01f * scene.bounds.diagonal());
        EXPECT_GE(double(m.prims.size()), fraction * scene.prim_count());
        EXPECT_TRUE(std::is_sorted(m.prims.begin(), m.prims.end()));
        if (fraction == 1.0) {
            EXPECT_EQ(m.prims.size(), scene.prim_count());
        }
        float farthest = 0;
        for (std::uint32_t v : m.vertices) farthest = std::max(farthest, std::abs(scene.vertices[v].x));
        if (fraction <= 0.1) {
            EXPECT_LT(farthest, 1.0f) << "the band is the middle of the long axis";
        }
    }
    for (double bad : {0.0, -0.1, 1.5, std::nan("")}) EXPECT_THROW(select_motion(scene, bad), InputError) << bad;

    Scene moved = scene;
    const SceneMotion m = select_motion(moved, 0.2);
    apply_motion(moved, m, 1);
    EXPECT_NE(moved.hash, scene.hash);
    EXPECT_FLOAT_EQ(moved.vertices[m.vertices[0]].x, scene.vertices[m.vertices[0]].x + m.offset);
    apply_motion(moved, m, 2);
    EXPECT_NEAR(moved.vertices[m.vertices[0]].x, scene.vertices[m.vertices[0]].x, 1e-6f);

    Scene spheres = random_spheres(3, 40, 0.05f);
    const SceneMotion s = select_motion(spheres, 0.25);
    EXPECT_EQ(s.spheres.size(), 10u);
    EXPECT_EQ(s.prims.size(), 10u);
}

TEST(SceneMotion, EveryKindStaysInItsRoomAndComesBack) {
    const Scene scene = scenes()[0];  // triangles and spheres
    const SceneMotion band = select_motion(scene, 0.3);
    for (const char* name : {"band", "random", "rotate", "scale"}) {
        Scene s = scene;
        const SceneMotion m = select_motion(s, 0.3, motion_kind(name));
        EXPECT_GE(double(m.prims.size()), 0.3 * s.prim_count()) << name;
        const Aabb room = motion_room(s, m);
        for (int step = 1; step <= 4; ++step) {
            apply_motion(s, m, step);
            EXPECT_TRUE(room.contains(s.bounds.lo) && room.contains(s.bounds.hi)) << name << " step " << step;
            if (step % 2 == 1) {
                EXPECT_NE(s.hash, scene.hash) << name << " moved nothing";
            }
        }
        float drift = 0;  // after an even step everything is back, up to rounding
        for (std::size_t v = 0; v < s.vertices.size(); ++v) drift = std::max(drift, length(s.vertices[v] - scene.vertices[v]));
        EXPECT_LT(drift, 1e-5f) << name;
        if (m.kind == MotionKind::random) {
            EXPECT_NE(m.prims, band.prims) << "random chooses other elements than the band";
        }
    }
    EXPECT_THROW(motion_kind("twist"), InputError);
}

TEST(Update, EveryMotionAnswersAsTheBruteForce) {
    // Rotations and scalings deform the tree differently from a translation (cells on every
    // axis), a random subset touches the whole tree: exact after every step all the same.
    for (Scene scene : scenes()) {
        const std::vector<Ray> rays = rays_for(scene);
        for (const char* kind : {"random", "rotate", "scale"}) {
            for (const char* text : {"linespace:N=4,d=3,leaf=2,count=1", "ntree:N=3,d=3,leaf=2,dense=1"}) {
                Scene s = scene;
                const SceneMotion motion = select_motion(s, 0.3, motion_kind(kind));
                std::unique_ptr<Accel> accel = make_accel(parse_accel_spec(text));
                BuildOptions options;
                options.room = motion_room(s, motion);
                accel->build(s, options);
                for (int step = 1; step <= 3; ++step) {
                    accel->remove(motion.prims);
                    apply_motion(s, motion, step);
                    accel->insert(motion.prims);
                    const std::string what = s.name + " " + text + " " + kind + ", step " + std::to_string(step);
                    EXPECT_GT(expect_matches_bruteforce(*accel, s, rays, what), 100) << what;
                }
            }
        }
    }
}

// ---- the command ---------------------------------------------------------------------------

/// `scene` as an OBJ file: shared vertices stay shared.
std::string write_obj(const TempDir& dir, const Scene& scene) {
    std::string text;
    for (const Vec3& v : scene.vertices) text += "v " + std::to_string(v.x) + " " + std::to_string(v.y) + " " + std::to_string(v.z) + "\n";
    for (std::size_t i = 0; i < scene.indices.size(); i += 3)
        text += "f " + std::to_string(scene.indices[i] + 1) + " " + std::to_string(scene.indices[i + 1] + 1) + " " +
                std::to_string(scene.indices[i + 2] + 1) + "\n";
    return write_file(dir / "meshes.obj", text);
}

TEST(UpdateCommand, UpdatesChecksEveryStepAndTimesUpdatedAgainstRebuilt) {
    const TempDir dir("lsb_update");
    Scene meshes = icosphere(3, Vec3(-0.3f, 0.1f, 0.0f), 0.5f);
    append(meshes, subdivided_cube(6, Vec3(0.2f, -0.6f, -0.2f), Vec3(0.7f, 0.4f, 0.3f)));
    const std::string obj = write_obj(dir, finalized(meshes, "meshes"));
    const std::string rays = dir.file("rays"), csv = dir.file("update.csv");
    ASSERT_EQ(lsbench("record --scene " + obj + " --out " + rays + " --res 24 --bounces 1").status, 0);
    const CliResult r = lsbench("update --scene " + obj + " --rays " + rays +
                                " --accel linespace:N=4,d=3,leaf=2,count=1 --accel ntree:N=4,d=2,dense=1 --accel "
                                "embree:refit=1 --move 0.2 --motion rotate --steps 3 --repetitions 1 --min-time 0.01 "
                                "--csv " + csv);
    ASSERT_EQ(r.status, 0) << r.out << r.err;
    EXPECT_NE(r.out.find("0 mismatches"), std::string::npos) << r.out;

    const std::vector<CsvRow> rows = read_rows(csv, update_csv_header());
    int steps = 0, traces = 0;
    for (const CsvRow& row : rows) {
        EXPECT_EQ(row.at("status"), "ok");
        EXPECT_EQ(row.at("moved_prims"), rows.front().at("moved_prims"));
        EXPECT_EQ(row.at("motion"), "rotate");
        if (row.at("batch").empty()) {
            ++steps;
            EXPECT_EQ(row.at("mismatches"), "0") << row.at("structure") << " step " << row.at("step");
            if (row.at("structure") != "embree") {
                EXPECT_EQ(row.at("rebuild_differences"), "0");
            }
            EXPECT_GT(std::stod(row.at("rays")), 500);
            EXPECT_GT(std::stod(row.at("rebuild_s")), 0);
            EXPECT_GE(std::stod(row.at("update_s")), std::stod(row.at("insert_s")));
        } else {
            ++traces;
            EXPECT_EQ(row.at("step"), "3");
            EXPECT_GT(std::stod(row.at("mrays_per_s")), 0);
            EXPECT_GT(std::stod(row.at("rebuilt_mrays_per_s")), 0);
        }
    }
    EXPECT_EQ(steps, 3 * 3);
    EXPECT_EQ(traces, 3 * 3);  // primary, bounce1, shadow
}

TEST(UpdateCommand, RefusesWhatItCannotUpdate) {
    const TempDir dir("lsb_update_bad");
    const std::string rays = dir.file("rays");
    ASSERT_EQ(lsbench("record --scene sphereflake:1 --out " + rays + " --res 8 --bounces 0").status, 0);
    const std::string base = "update --scene sphereflake:1 --rays " + rays + " ";
    expect_input_error(lsbench(base + "--accel ntree:N=4,d=2"), "does not update in place");
    expect_input_error(lsbench(base + "--accel embree"), "does not update in place");
    for (const char* bad : {"0", "-0.5", "1.5", "nan"})
        expect_input_error(lsbench(base + "--accel ntree:dense=1 --move " + std::string(bad)), "--move");
    expect_input_error(lsbench(base + "--accel ntree:dense=1 --steps 0"), "--steps");
    expect_input_error(lsbench(base + "--accel ntree:dense=1 --motion twist"), "--motion twist");
    expect_input_error(lsbench(base + "--accel linespace:count=1,approx=2"), "do not go together");
    const std::string other = write_file(dir / "other.csv", "scene,something\nx,1\n");
    expect_input_error(lsbench(base + "--accel ntree:dense=1 --csv " + other), "other columns");
    expect_input_error(lsbench("bench --scene sphereflake:1 --rays " + rays + " --accel grid --csv " + other),
                       "other columns");
}

}  // namespace
}  // namespace lsb
