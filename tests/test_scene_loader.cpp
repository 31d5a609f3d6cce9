// io/scene_loader.h: the scene folder follows LSB_SCENE_DIR, and a missing manifest file is a
// one-line input error that names it.
#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

#include "core/error.h"
#include "io/scene_loader.h"
#include "tests/support/temp_files.h"

namespace lsb {
namespace {

using namespace lsb::testing;

/// load_scene must refuse the file with an InputError whose one-line message names it.
void expect_input_error(const std::string& arg, const std::string& expected_part = "") {
    try {
        load_scene(arg);
        ADD_FAILURE() << "no InputError for " << arg;
    } catch (const InputError& e) {
        const std::string message = e.what();
        EXPECT_NE(message.find(arg), std::string::npos) << "message does not name the input: " << message;
        EXPECT_EQ(message.find('\n'), std::string::npos) << "message is not one line: " << message;
        if (!expected_part.empty()) {
            EXPECT_NE(message.find(expected_part), std::string::npos) << "message: " << message;
        }
    } catch (const std::exception& e) {
        ADD_FAILURE() << "expected InputError for " << arg << ", got: " << e.what();
    }
}

TEST(SceneDir, FollowsLsbSceneDir) {
    const char* old = std::getenv("LSB_SCENE_DIR");
    const std::string saved = old ? old : "";
    ::setenv("LSB_SCENE_DIR", "/some/where", 1);
    EXPECT_EQ(scene_dir(), "/some/where");
    ::unsetenv("LSB_SCENE_DIR");
    EXPECT_FALSE(scene_dir().empty());
    if (old) ::setenv("LSB_SCENE_DIR", saved.c_str(), 1);
}

TEST(SceneDir, MissingManifestFileIsAClearError) {
    const char* old = std::getenv("LSB_SCENE_DIR");
    const std::string saved = old ? old : "";
    TempDir dir("lsb_test_io");
    ::setenv("LSB_SCENE_DIR", dir.file("").c_str(), 1);
    expect_input_error("bunny", "LSB_SCENE_DIR");
    if (old) ::setenv("LSB_SCENE_DIR", saved.c_str(), 1);
    else ::unsetenv("LSB_SCENE_DIR");
}

}  // namespace
}  // namespace lsb
