#include "io/scene_manifest.h"

#include "io/sphereflake.h"

namespace lsb {

namespace {

constexpr Vec3 kUpY(0, 1, 0);
constexpr Vec3 kUpZ(0, 0, 1);

}  // namespace

// long by design: a data table, the five scenes with three views and lights each.
std::span<const ManifestScene> scene_manifest() {
    // Views and lights were placed against the bounds of scenes/SOURCES.md and checked by
    // tracing them (tests/test_io.cpp). A function-local static: safe in static initialisers.
    static const std::array<ManifestScene, 5> manifest = {{
        {"bunny", "bunny.ply.gz", -1, false,
         {{
             // Profile from +Z, the bunny facing left (-X), a little above.
             {Vec3(-0.0168f, 0.1349f, 0.2473f), Vec3(-0.0168f, 0.1100f, -0.0015f), kUpY, 45.0f},
             // From behind on the right (+X), above: back and tail.
             {Vec3(0.1553f, 0.2132f, 0.1476f), Vec3(-0.0168f, 0.1100f, -0.0015f), kUpY, 45.0f},
             // Three-quarter front view from -X, -Z: the face towards the camera.
             {Vec3(-0.2166f, 0.1225f, -0.1513f), Vec3(-0.0168f, 0.1100f, -0.0015f), kUpY, 45.0f},
         }},
         // Above the object on three sides, a few object sizes away.
         {Vec3(0.20f, 0.45f, 0.30f), Vec3(-0.35f, 0.35f, 0.15f), Vec3(0.05f, 0.50f, -0.35f)}},

        {"dragon", "dragon.ply.gz", -1, false,
         {{
             // Profile from +Z, the dragon's length across the image, head on the left.
             {Vec3(-0.0059f, 0.1519f, 0.2641f), Vec3(-0.0059f, 0.1250f, -0.0046f), kUpY, 45.0f},
             // From the tail's side (+X) and above.
             {Vec3(0.1752f, 0.2285f, 0.1506f), Vec3(-0.0059f, 0.1250f, -0.0046f), kUpY, 45.0f},
             // Three-quarter front view from -X, -Z: the head towards the camera.
             {Vec3(-0.2014f, 0.1511f, -0.1740f), Vec3(-0.0059f, 0.1250f, -0.0046f), kUpY, 45.0f},
         }},
         // Above the object on three sides, a few object sizes away.
         {Vec3(0.25f, 0.50f, 0.35f), Vec3(-0.40f, 0.40f, 0.20f), Vec3(0.05f, 0.55f, -0.40f)}},

        {"sphereflake", "", 6, false,
         {{
             spd_sphereflake_camera(),
             // Low, from the other side, the floor's horizon in the upper part of the image.
             {Vec3(-2.2000f, -1.6000f, 0.4000f), Vec3(0.0f, 0.0f, 0.0f), kUpZ, 45.0f},
             // Steeply from above.
             {Vec3(0.6000f, -0.9000f, 2.9000f), Vec3(0.0f, 0.0f, 0.0f), kUpZ, 45.0f},
         }},
         {spd_sphereflake_lights()[0], spd_sphereflake_lights()[1], spd_sphereflake_lights()[2]}},

        {"sponza", "sponza_dabrovic.obj.gz", -1, true,
         {{
             // Down the length of the atrium (+X) from its -X end, at eye height.
             {Vec3(-13.0f, 2.0f, 0.0f), Vec3(10.0f, 3.5f, 0.0f), kUpY, 45.0f},
             // Back from the +X end, slightly off axis.
             {Vec3(12.0f, 1.8f, -1.0f), Vec3(-10.0f, 3.0f, 1.0f), kUpY, 45.0f},
             // From the -Z arcade across the atrium, up at the far gallery.
             {Vec3(2.0f, 1.6f, -5.5f), Vec3(-4.0f, 3.5f, 6.0f), kUpY, 45.0f},
         }},
         // Over the middle of the open atrium, and in the two halves of the nave.
         {Vec3(0.0f, 12.0f, 0.0f), Vec3(-9.0f, 5.0f, 1.5f), Vec3(9.0f, 5.0f, -1.5f)}},

        {"conference", "conference.obj.gz", -1, true,
         {{
             // From the (-X, -Z) corner at standing eye height, across the table.
             {Vec3(-900.0f, 420.0f, -950.0f), Vec3(900.0f, 150.0f, 100.0f), kUpY, 45.0f},
             // Back from the opposite (+X, +Z) corner.
             {Vec3(1500.0f, 400.0f, 500.0f), Vec3(0.0f, 200.0f, -300.0f), kUpY, 45.0f},
             // From the -Z wall down across the middle of the table.
             {Vec3(300.0f, 450.0f, -900.0f), Vec3(300.0f, 150.0f, 400.0f), kUpY, 45.0f},
         }},
         // Under the ceiling (y = 650), spread along the room.
         {Vec3(-400.0f, 600.0f, -200.0f), Vec3(600.0f, 600.0f, 0.0f), Vec3(1300.0f, 600.0f, 300.0f)}},
    }};
    return manifest;
}

const ManifestScene* find_manifest_scene(std::string_view name) {
    for (const ManifestScene& s : scene_manifest())
        if (s.name == name) return &s;
    return nullptr;
}

}  // namespace lsb
