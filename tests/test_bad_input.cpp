// Every bad input, seen from the command line: lsbench exits with status 2 and
// one error line that says what is wrong and where. The readers' own tests (test_io.cpp,
// test_batch.cpp) cover these cases through the library; test_cli.cpp covers missing files,
// unknown structures and keys, bad options, foreign, corrupt and truncated batches. This file
// adds the rest at the CLI level: unreadable, empty, truncated, garbage and lying scene files,
// batch headers that lie, structures over the memory budget, outputs that cannot be written.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>
#include <zlib.h>

#include <cstddef>
#include <cstring>
#include <filesystem>
#include <limits>
#include <memory>
#include <string>

#include "rays/batch_file.h"
#include "tests/support/lsbench_process.h"
#include "tests/support/temp_files.h"

namespace lsb {
namespace {

namespace fs = std::filesystem;
using namespace lsb::testing;

/// A valid ASCII PLY: a quad and a triangle over five vertices.
const std::string kPly =
    "ply\nformat ascii 1.0\nelement vertex 5\nproperty float x\nproperty float y\nproperty float z\n"
    "element face 2\nproperty list uchar int vertex_indices\nend_header\n"
    "0 0 0\n1 0 0\n1 1 0\n0 1 0\n0.5 0.5 1\n4 0 1 2 3\n3 0 1 4\n";

/// The same mesh as a binary little-endian PLY with float coordinates.
std::string binary_ply(float first_x = 0.0f) {
    std::string s =
        "ply\nformat binary_little_endian 1.0\nelement vertex 5\nproperty float x\nproperty float y\n"
        "property float z\nelement face 2\nproperty list uchar int vertex_indices\nend_header\n";
    const float xyz[5][3] = {{first_x, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0.5f, 0.5f, 1}};
    s.append(reinterpret_cast<const char*>(xyz), sizeof xyz);
    const std::int32_t quad[4] = {0, 1, 2, 3}, tri[3] = {0, 1, 4};
    s += char(4);
    s.append(reinterpret_cast<const char*>(quad), sizeof quad);
    s += char(3);
    s.append(reinterpret_cast<const char*>(tri), sizeof tri);
    return s;
}

std::string replaced(std::string s, const std::string& from, const std::string& to) {
    const auto at = s.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return at == std::string::npos ? s : s.replace(at, from.size(), to);
}

const std::string kObj = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n";

struct BadInput : ::testing::Test {
    static inline std::unique_ptr<TempDir> temp;
    static inline fs::path dir;
    static void SetUpTestSuite() {
        temp = std::make_unique<TempDir>("lsb_bad_input");
        dir = temp->path();
        const CliResult r = lsbench("record --scene sphereflake:1 --out " + rays().string() + " --res 16 --bounces 1");
        ASSERT_EQ(r.status, 0) << r.err;
        // The valid files really load: each bad variant below fails for its own defect.
        for (const std::string& good : {write_file(dir / "good.ply", kPly), write_file(dir / "good_bin.ply", binary_ply()),
                                         write_file(dir / "good.obj", kObj)}) {
            const CliResult ok = lsbench("record --scene " + good + " --out " + (dir / "good_out").string() +
                                         " --res 8 --bounces 0");
            ASSERT_EQ(ok.status, 0) << good << ": " << ok.err;
        }
    }
    static void TearDownTestSuite() { temp.reset(); }
    static fs::path rays() { return dir / "sf1"; }

    /// Status 2 from `record --scene <file>`, the message naming the file and `needle`.
    static void expect_scene_refused(const std::string& file, const std::string& needle) {
        SCOPED_TRACE(file);
        const CliResult r = lsbench("record --scene " + file + " --out " + (dir / "out").string() + " --res 8 --bounces 0");
        expect_input_error(r, needle);
        expect_input_error(r, file);
    }

    /// A copy of the recorded folder whose primary batch is `bytes`.
    static fs::path batch_folder(const std::string& name, const std::string& bytes) {
        const fs::path folder = dir / name;
        fs::create_directories(folder);
        write_file(folder / "primary.rays", bytes);
        return folder;
    }
    static void expect_batch_refused(const fs::path& folder, const std::string& needle) {
        SCOPED_TRACE(folder.string());
        expect_input_error(lsbench("verify --scene sphereflake:1 --rays " + folder.string() + " --accel bruteforce"), needle);
    }

    /// The recorded primary batch with its header changed by `edit` and its header CRC fixed,
    /// as a writer of another version would make it.
    template <class Edit>
    static std::string edited_batch(Edit edit, bool fix_crc = true) {
        std::string bytes = read_file(rays() / "primary.rays");
        BatchHeader h;
        std::memcpy(&h, bytes.data(), sizeof h);
        edit(h);
        if (fix_crc)
            h.header_crc = std::uint32_t(crc32(crc32(0L, Z_NULL, 0), reinterpret_cast<const Bytef*>(&h),
                                               offsetof(BatchHeader, header_crc)));
        std::memcpy(bytes.data(), &h, sizeof h);
        return bytes;
    }
};

// ---------------------------------------------------------------------------------------------
// Scene files

TEST_F(BadInput, UnreadableSceneFile) {
    // A directory where the file should be: unreadable for anyone, root included.
    fs::create_directories(dir / "folder.ply");
    expect_scene_refused((dir / "folder.ply").string(), "is a directory");
}

TEST_F(BadInput, SceneFileWithoutReadPermission) {
    const std::string file = write_file(dir / "locked.ply", kPly);
    ::chmod(file.c_str(), 0);
    if (::access(file.c_str(), R_OK) == 0)  // root reads it anyway
        GTEST_SKIP() << "running as root: chmod 000 does not block reads (UnreadableSceneFile covers unreadable paths)";
    expect_scene_refused(file, "cannot open");
}

TEST_F(BadInput, EmptySceneFiles) {
    expect_scene_refused(write_file(dir / "empty.ply", ""), "not a PLY file");
    expect_scene_refused(write_file(dir / "empty.obj", ""), "no faces");
    expect_scene_refused(write_file(dir / "empty.ply.gz", ""), "gzip");
    expect_scene_refused(write_file(dir / "empty_member.obj.gz", gzipped("")), "no faces");
}

TEST_F(BadInput, TruncatedSceneFiles) {
    expect_scene_refused(write_file(dir / "cut.ply", kPly.substr(0, kPly.size() - 8)), "declares 2 face records");
    expect_scene_refused(write_file(dir / "cut_record.ply", kPly.substr(0, kPly.size() - 3)), "ends inside face record 1");
    const std::string bin = binary_ply();
    expect_scene_refused(write_file(dir / "cut_bin.ply", bin.substr(0, bin.size() - 3)), "face");
    expect_scene_refused(write_file(dir / "cut_header.ply", kPly.substr(0, 40)), "end_header");
    const std::string gz = gzipped(kPly);
    expect_scene_refused(write_file(dir / "cut.ply.gz", gz.substr(0, gz.size() / 2)), "truncated gzip");
}

TEST_F(BadInput, GarbageSceneFiles) {
    expect_scene_refused(write_file(dir / "garbage.ply", random_bytes(4096, 1)), "not a PLY file");
    expect_scene_refused(write_file(dir / "garbage_body.ply", replaced(kPly, "0 0 0\n1 0 0", "0 0 0\n\x01\xfe\x7f 0 0")),
                         "is not a valid float");
    expect_scene_refused(write_file(dir / "garbage.obj", random_bytes(4096, 2)), "garbage.obj");
    expect_scene_refused(write_file(dir / "text.obj", "this is not an OBJ file\nat all\n"), "no faces");
    expect_scene_refused(write_file(dir / "garbage.obj.gz", random_bytes(512, 3)), "not a gzip file");
}

TEST_F(BadInput, PlyHeadersLyingAboutCountsAndTypes) {
    expect_scene_refused(write_file(dir / "more_vertices.ply", replaced(kPly, "vertex 5", "vertex 6")), "vertex");
    expect_scene_refused(write_file(dir / "fewer_faces.ply", replaced(kPly, "face 2", "face 1")),
                         "more data after the last element");
    expect_scene_refused(write_file(dir / "absurd_faces.ply", replaced(kPly, "face 2", "face 3000000000")),
                         "more than the");
    expect_scene_refused(write_file(dir / "absurd_vertices_bin.ply", replaced(binary_ply(), "vertex 5", "vertex 4000000000")),
                         "more than the");
    // Binary data of floats declared as doubles: the records do not line up with the bytes.
    const std::string doubles = replaced(replaced(replaced(binary_ply(), "float x", "double x"), "float y", "double y"),
                                         "float z", "double z");
    expect_scene_refused(write_file(dir / "doubles_declared.ply", doubles), "doubles_declared.ply");
    expect_scene_refused(write_file(dir / "int_declared.ply", replaced(kPly, "float y", "int y")), "is not a valid int");
    expect_scene_refused(write_file(dir / "unknown_type.ply", replaced(kPly, "float z", "float3 z")),
                         "unknown property type");
    expect_scene_refused(write_file(dir / "float_indices.ply", replaced(kPly, "uchar int", "uchar float")),
                         "not a list of integers");
}

TEST_F(BadInput, FaceIndicesOutOfRange) {
    expect_scene_refused(write_file(dir / "index.ply", replaced(kPly, "3 0 1 4", "3 0 1 5")), "uses vertex 5 of 5");
    expect_scene_refused(write_file(dir / "negative.ply", replaced(kPly, "3 0 1 4", "3 0 -1 4")), "uses vertex -1");
    expect_scene_refused(write_file(dir / "index.obj", replaced(kObj, "f 1 2 3 4", "f 1 2 3 5")), "uses vertex 5 of 4");
    expect_scene_refused(write_file(dir / "relative.obj", replaced(kObj, "f 1 2 3 4", "f -1 -2 -5")), "uses vertex");
}

TEST_F(BadInput, NanAndInfCoordinates) {
    expect_scene_refused(write_file(dir / "nan.ply", replaced(kPly, "0.5 0.5 1", "0.5 nan 1")), "NaN or infinite");
    expect_scene_refused(write_file(dir / "inf.ply", replaced(kPly, "0.5 0.5 1", "0.5 inf 1")), "NaN or infinite");
    expect_scene_refused(write_file(dir / "overflow.ply", replaced(kPly, "0.5 0.5 1", "0.5 1e39 1")),
                         "'1e39' is not a valid float");
    expect_scene_refused(write_file(dir / "nan_bin.ply", binary_ply(std::numeric_limits<float>::quiet_NaN())),
                         "NaN or infinite");
    expect_scene_refused(write_file(dir / "inf_bin.ply", binary_ply(-std::numeric_limits<float>::infinity())),
                         "NaN or infinite");
    expect_scene_refused(write_file(dir / "overflow.obj", replaced(kObj, "v 1 1 0", "v 1 1e39 0")), "NaN or infinite");
}

// ---------------------------------------------------------------------------------------------
// Ray batch files

TEST_F(BadInput, BatchWithWrongMagic) {
    expect_batch_refused(batch_folder("magic", edited_batch([](BatchHeader& h) { std::memcpy(h.magic, "LSBRAYZ", 8); })),
                         "wrong magic");
    expect_batch_refused(batch_folder("not_a_batch", random_bytes(4800, 4)), "wrong magic");
}

TEST_F(BadInput, BatchWithWrongVersion) {
    expect_batch_refused(batch_folder("version", edited_batch([](BatchHeader& h) { h.version = 3; })),
                         "format version 3; this lsbench reads versions 1 and 2 (record it again");
}

TEST_F(BadInput, BatchWithAbsurdCounts) {
    // With the header checksum fixed, the count itself is refused against the file size.
    expect_batch_refused(batch_folder("absurd", edited_batch([](BatchHeader& h) { h.count = std::uint64_t(1) << 60; })),
                         "truncated or padded");
    expect_batch_refused(batch_folder("max", edited_batch([](BatchHeader& h) { h.count = ~std::uint64_t(0); })),
                         "truncated or padded");
    expect_batch_refused(batch_folder("one_more", edited_batch([](BatchHeader& h) { h.count += 1; })),
                         "truncated or padded");
    // Without, the checksum catches it first.
    expect_batch_refused(
        batch_folder("absurd_crc", edited_batch([](BatchHeader& h) { h.count = std::uint64_t(1) << 60; }, false)),
        "corrupt header");
}

TEST_F(BadInput, BatchWithUnknownKind) {
    expect_batch_refused(batch_folder("kind", edited_batch([](BatchHeader& h) { h.kind = 24; })), "unknown batch kind 24");
}

TEST_F(BadInput, EmptyAndUnreadableBatchFiles) {
    expect_batch_refused(batch_folder("empty", ""), "truncated");
    const fs::path folder = dir / "batch_is_a_folder";
    fs::create_directories(folder / "primary.rays");
    expect_batch_refused(folder, "primary.rays");
    expect_input_error(lsbench("verify --scene sphereflake:1 --rays " + write_file(dir / "plain_file", "x") +
                               " --accel bruteforce"),
                       "plain_file' is a file; it takes the folder");
    expect_input_error(lsbench("verify --scene sphereflake:1 --rays " + (dir / "no_such_folder").string() +
                               " --accel bruteforce"),
                       "no_such_folder' does not exist");
    fs::create_directories(dir / "no_batches");
    expect_batch_refused(dir / "no_batches", "holds no batches");
}

TEST_F(BadInput, BatchOfAnotherSceneForEveryCommand) {
    // test_cli.cpp checks verify; bench must refuse it the same way.
    expect_input_error(lsbench("bench --scene sphereflake:2 --rays " + rays().string() + " --accel grid --repetitions 1"),
                       "another scene");
}

// ---------------------------------------------------------------------------------------------
// Structures

TEST_F(BadInput, UnknownStructuresAndParametersInEveryCommand) {
    const std::string v = "verify --scene sphereflake:1 --rays " + rays().string();
    expect_input_error(lsbench(v + " --accel linespace:N=4,d=2,x=1"), "accepted: N=2..16, d=1..8");
    expect_input_error(lsbench(v + " --accel linespace:N="), "out of range");
    expect_input_error(lsbench(v + " --accel octree:depth=0"), "depth=1..12");
    expect_input_error(lsbench(v + " --accel 'grid:res=1;rm'"), "grid");
    expect_input_error(lsbench(v + " --accel LineSpace"), "unknown structure 'LineSpace'");
    expect_input_error(lsbench("bench --scene sphereflake:1 --rays " + rays().string() + " --accel kdtree"),
                       "unknown structure 'kdtree'");
    expect_input_error(lsbench("record --scene sphereflake:1 --out " + (dir / "t").string() + " --tracer bvh"),
                       "unknown structure 'bvh'");
    expect_input_error(lsbench("render --scene sphereflake:1 --accel ntree:N=0 --out " + (dir / "x.png").string()),
                       "out of range");
}

TEST_F(BadInput, StructuresOverTheMemoryBudgetAreRefusedWithTheEstimate) {
    const std::string v = "verify --scene sphereflake:1 --rays " + rays().string();
    // 16^3 children per node, 8 levels: far more than 100 MB on any scene.
    CliResult r = lsbench(v + " --accel linespace:N=16,d=8 --memory-budget 100000000");
    expect_input_error(r, "needs at least");
    expect_input_error(r, "memory budget is 95.4 MiB (100000000 bytes)");
    expect_input_error(lsbench(v + " --accel ntree:N=16,d=8 --memory-budget 10"), "memory budget is 10 bytes");
    r = lsbench(v + " --accel grid:res=512 --memory-budget 10000000");
    expect_input_error(r, "structure 'grid:res=512' needs at least");
    expect_input_error(lsbench(v + " --accel octree:depth=12,leaf=1 --memory-budget 1000"), "memory budget");
    // Embree is refused before its build from an estimate; the reference keeps the default budget.
    r = lsbench(v + " --accel embree --memory-budget 1000");
    expect_input_error(r, "structure 'embree' needs at least");
    expect_input_error(r, "bytes per primitive");
    expect_input_error(lsbench("bench --scene sphereflake:1 --rays " + rays().string() +
                               " --accel linespace:N=16,d=8 --memory-budget 100000000 --repetitions 1"),
                       "memory budget");
}

// ---------------------------------------------------------------------------------------------
// Outputs that cannot be written (/proc refuses new files, root included)

TEST_F(BadInput, OutputsThatCannotBeWritten) {
    const std::string v = "verify --scene sphereflake:1 --rays " + rays().string() + " --accel bruteforce";
    expect_input_error(lsbench(v + " --csv /proc/lsb_no/out.csv"), "/proc/lsb_no/out.csv");
    const std::string b = "bench --scene sphereflake:1 --rays " + rays().string() + " --accel grid --repetitions 1";
    expect_input_error(lsbench(b + " --csv /proc/lsb_no.csv"), "/proc/lsb_no.csv");
    expect_input_error(lsbench("render --scene sphereflake:1 --res 8 --out /proc/lsb_no.png"), "/proc/lsb_no.png");
    // A regular file in the way of the output folder.
    const std::string file = write_file(dir / "a_file", "x");
    expect_input_error(lsbench("record --scene sphereflake:1 --out " + file + "/rays"), file);
    const std::string plan =
        write_file(dir / "plan.csv", "scene,accel,batches,res,bounces,view\nsphereflake:1,bruteforce,all,8,0,0\n");
    expect_input_error(lsbench("sweep --plan " + plan + " --out /proc/lsb_no_sweep"), "/proc/lsb_no_sweep");
}

}  // namespace
}  // namespace lsb
