// Every bad input, seen from the command line: lsbench exits with status 2 and
// one error line that says what is wrong and where. Bad scene files and scene arguments are
// test_bad_scene_files.cpp's, by one rule; test_batch_file.cpp covers the batch reader through the
// library; test_cli.cpp covers missing files, unknown structures and keys, bad options, foreign,
// corrupt and truncated batches. This file adds the rest at the CLI level: batch headers that
// lie, structures over the memory budget, outputs that cannot be written.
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

struct BadInput : ::testing::Test {
    static inline std::unique_ptr<TempDir> temp;
    static inline fs::path dir;
    static void SetUpTestSuite() {
        temp = std::make_unique<TempDir>("lsb_bad_input");
        dir = temp->path();
        const CliResult r = lsbench("record --scene sphereflake:1 --out " + rays().string() + " --res 16 --bounces 1");
        ASSERT_EQ(r.status, 0) << r.err;
    }
    static void TearDownTestSuite() { temp.reset(); }
    static fs::path rays() { return dir / "sf1"; }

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
