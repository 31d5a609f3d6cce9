#include "harness/batch_set.h"

#include <cstring>

#include <fmt/format.h>

#include <filesystem>

#include "core/error.h"
#include "rays/pixel_file.h"

namespace lsb {

std::vector<BatchKind> select_batches(const std::string& dir, const std::vector<std::string>& names) {
    if (!std::filesystem::is_directory(dir)) {
        if (std::filesystem::exists(dir))
            throw InputError(fmt::format("--rays '{}' is a file; it takes the folder 'lsbench record --out' wrote "
                                         "(holding primary.rays, bounce1.rays, ...)", dir));
        throw InputError(fmt::format("ray folder '{}' does not exist", dir));
    }
    std::vector<BatchKind> kinds;
    if (names.empty()) {
        for (BatchKind k : all_batch_kinds())
            if (std::filesystem::exists(batch_path(dir, k))) kinds.push_back(k);
        if (kinds.empty())
            throw InputError(fmt::format("ray folder '{}' holds no batches (record them with 'lsbench record')", dir));
        return kinds;
    }
    for (const std::string& n : names) {
        const auto k = parse_batch_name(n);
        if (!k) throw InputError(fmt::format("unknown batch '{}' (accepted: primary, bounce1..bounce10, shadow, diffuse1..diffuse10, ao, random)", n));
        if (!std::filesystem::exists(batch_path(dir, *k)))
            throw InputError(fmt::format("batch '{}' is not in ray folder '{}'", n, dir));
        kinds.push_back(*k);
    }
    return kinds;
}

void check_batch_headers(const std::string& dir, const std::vector<BatchKind>& kinds, std::uint64_t scene_hash) {
    for (BatchKind k : kinds) read_batch_header(batch_path(dir, k), scene_hash);
}

LoadedBatch loaded_batch(RayBatch batch) {
    LoadedBatch b;
    b.traceable = select_traceable(batch.rays);
    b.coherence = batch_coherence(batch.rays);
    b.batch = std::move(batch);
    return b;
}

std::vector<LoadedBatch> load_batches(const std::string& dir, const std::vector<BatchKind>& kinds,
                                      std::uint64_t scene_hash) {
    std::vector<LoadedBatch> out;
    for (BatchKind kind : kinds) {
        RayBatch batch = read_batch(batch_path(dir, kind), scene_hash);
        // Pixels, when recorded, for the tiled order; checked against the batch when read.
        const std::string pixels = pixel_path(dir, kind);
        if (std::filesystem::exists(pixels)) batch.pixels = read_pixels(pixels, batch);
        out.push_back(loaded_batch(std::move(batch)));
    }
    return out;
}

void put_in_order(LoadedBatch& batch, RayOrder order, const Aabb& bounds) {
    if (order == batch.order) return;
    if (order == RayOrder::sorted) {
        batch.traceable = sorted_by_octant_and_origin(select_traceable(batch.batch.rays), bounds);
    } else if (order == RayOrder::tile8) {
        if (batch.batch.pixels.size() != batch.batch.rays.size())
            throw InputError(fmt::format("--order tile8 needs the pixel of every ray of batch {}, and its folder has "
                                         "no {}.pixels: record it again with this lsbench ('lsbench record')",
                                         batch_name(batch.batch.kind), batch_name(batch.batch.kind)));
        batch.traceable = tiled_by_pixel(select_traceable(batch.batch.rays), batch.batch.pixels, batch.batch.resolution);
    } else {
        batch.traceable = select_traceable(batch.batch.rays);
    }
    batch.order = order;
}

/// How many rays `got` answers differently from `want`: another primitive or other t bits
/// (closest hit), another flag (any hit).
std::uint64_t answer_differences(const Accel& want, const Accel& got, const LoadedBatch& b, int threads) {
    std::uint64_t n = 0;
    const Coherence coherence = coherence_of(b.batch.kind);
    if (is_any_hit(b.batch.kind)) {
        std::vector<std::uint8_t> x, y;
        trace_occluded(want, b.traceable, threads, x, nullptr, coherence);
        trace_occluded(got, b.traceable, threads, y, nullptr, coherence);
        for (std::size_t i = 0; i < x.size(); ++i) n += x[i] != y[i];
        return n;
    }
    std::vector<Hit> x, y;
    trace_closest(want, b.traceable, threads, x, nullptr, coherence);
    trace_closest(got, b.traceable, threads, y, nullptr, coherence);
    for (std::size_t i = 0; i < x.size(); ++i)
        n += x[i].prim != y[i].prim || std::memcmp(&x[i].t, &y[i].t, sizeof(float)) != 0;
    return n;
}

}  // namespace lsb
