#include "harness/results_csv.h"

#include <fmt/format.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <ctime>
#include <fstream>
#include <iterator>
#include <memory>

#include "core/error.h"
#include "harness/result_columns.h"

#ifndef LSB_SOURCE_DIR
#define LSB_SOURCE_DIR "."
#endif

namespace lsb {
namespace {

std::string run_command(const std::string& cmd) {
    std::unique_ptr<FILE, int (*)(FILE*)> pipe(popen(cmd.c_str(), "r"), pclose);
    if (!pipe) return {};
    std::array<char, 256> buf{};
    std::string out;
    while (std::fgets(buf.data(), int(buf.size()), pipe.get())) out += buf.data();
    while (!out.empty() && (out.back() == '\n' || out.back() == '\r')) out.pop_back();
    return out;
}

std::string cpu_model() {
    std::ifstream in("/proc/cpuinfo");
    std::string line;
    while (std::getline(in, line))
        if (line.rfind("model name", 0) == 0) {
            const auto colon = line.find(':');
            return colon == std::string::npos ? line : line.substr(line.find_first_not_of(' ', colon + 1));
        }
    return "unknown";
}

std::string quote(const std::string& s) { return csv_quote(s); }

template <class T>
std::string opt(const std::optional<T>& v) {
    if (!v) return {};
    if constexpr (std::is_floating_point_v<T>) return fmt::format("{:.6g}", *v);
    else return fmt::format("{}", *v);
}

/// The update CSV's columns (HARNESS.md, "Update CSV"; tests/python reads this list).
const char* const kUpdateColumns[] = {
    "scene", "prims", "structure", "params", "accel_settings", "threads", "step", "move_fraction",
    "motion", "moved_prims", "batch", "rays", "remove_s", "insert_s", "update_s", "rebuild_s", "embree_rebuild_s",
    "mismatches", "ties", "rebuild_differences", "memory_bytes", "rebuilt_memory_bytes", "mrays_per_s",
    "rebuilt_mrays_per_s", "status", "git_sha", "cpu", "date"};

/// Fields (or column names) joined into one CSV line.
std::string joined_fields(const std::vector<std::string>& fields) {
    std::string out;
    for (std::size_t i = 0; i < fields.size(); ++i) out += (i ? "," : "") + fields[i];
    return out;
}

}  // namespace

RunContext RunContext::current() {
    RunContext c;
    const std::string dir = LSB_SOURCE_DIR;
    c.git_sha = run_command("git -C '" + dir + "' rev-parse --short=12 HEAD 2>/dev/null");
    if (c.git_sha.empty()) c.git_sha = "unknown";
    else if (!run_command("git -C '" + dir + "' status --porcelain --untracked-files=no 2>/dev/null").empty())
        c.git_sha += "-dirty";
    c.cpu = cpu_model();
    return c.now();
}

RunContext RunContext::now() const {
    RunContext c = *this;
    const std::time_t now = std::time(nullptr);
    char buf[32];
    std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
    c.date = buf;
    return c;
}

const std::vector<std::string>& result_columns() {
    static const std::vector<std::string> cols = [] {
        std::vector<std::string> names;
        for (const ResultColumn& c : result_column_table()) names.emplace_back(c.name);
        return names;
    }();
    return cols;
}

std::string csv_header() { return joined_fields(result_columns()); }

std::string csv_line(const ResultRow& r) {
    std::vector<std::string> fields;
    for (const ResultColumn& c : result_column_table()) fields.push_back(c.cell(r));
    return joined_fields(fields);
}

std::vector<std::string> split_csv_line(const std::string& line) {
    std::vector<std::string> fields(1);
    bool quoted = false;
    for (std::size_t i = 0; i < line.size(); ++i) {
        const char c = line[i];
        if (quoted) {
            if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') fields.back() += '"', ++i;
            else if (c == '"') quoted = false;
            else fields.back() += c;
        } else if (c == '"') quoted = true;
        else if (c == ',') fields.emplace_back();
        else if (c != '\r') fields.back() += c;
    }
    return fields;
}

std::string csv_quote(const std::string& s) {
    if (s.find_first_of(",\"\n") == std::string::npos) return s;
    std::string out = "\"";
    for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
    return out + "\"";
}

CsvAppender::CsvAppender(const std::string& path, const std::string& header) : path_(path) {
    file_ = std::fopen(path.c_str(), "a+");
    if (!file_) throw InputError(fmt::format("cannot write CSV '{}': {}", path, std::strerror(errno)));
    std::fseek(file_, 0, SEEK_END);
    if (std::ftell(file_) == 0) {
        std::fputs((header + "\n").c_str(), file_);
        std::fflush(file_);
        return;
    }
    std::rewind(file_);
    std::string first;
    for (int c = std::fgetc(file_); c != EOF && c != '\n'; c = std::fgetc(file_)) first += char(c);
    std::fseek(file_, 0, SEEK_END);
    if (first != header) {
        std::fclose(file_);
        file_ = nullptr;
        throw InputError(fmt::format("CSV '{}' has other columns (another command or lsbench version wrote it): "
                                     "append to a new file",
                                     path));
    }
}

CsvAppender::~CsvAppender() {
    if (file_) std::fclose(file_);
}

void CsvAppender::append(const std::vector<std::string>& fields) {
    const std::string line = joined_fields(fields) + "\n";
    if (std::fputs(line.c_str(), file_) < 0 || std::fflush(file_) != 0)
        throw InputError(fmt::format("cannot write CSV '{}': {}", path_, std::strerror(errno)));
    ::fsync(fileno(file_));
}

const std::vector<std::string>& update_columns() {
    static const std::vector<std::string> cols(std::begin(kUpdateColumns), std::end(kUpdateColumns));
    return cols;
}

std::string update_csv_header() { return joined_fields(update_columns()); }

std::string csv_line(const UpdateRow& r) {
    const std::string update_s = r.remove_s && r.insert_s ? opt(std::optional<double>(*r.remove_s + *r.insert_s)) : "";
    return joined_fields({quote(r.scene), fmt::format("{}", r.prims), quote(r.structure), quote(r.params),
                  quote(r.accel_settings), fmt::format("{}", r.threads), fmt::format("{}", r.step),
                  fmt::format("{:.6g}", r.move_fraction), quote(r.motion), fmt::format("{}", r.moved_prims), quote(r.batch),
                  fmt::format("{}", r.rays), opt(r.remove_s), opt(r.insert_s), update_s, opt(r.rebuild_s),
                  opt(r.embree_rebuild_s), opt(r.mismatches), opt(r.ties), opt(r.rebuild_differences),
                  opt(r.memory_bytes), opt(r.rebuilt_memory_bytes), opt(r.mrays_per_s), opt(r.rebuilt_mrays_per_s),
                  quote(r.status), quote(r.context.git_sha), quote(r.context.cpu), quote(r.context.date)});
}

}  // namespace lsb
