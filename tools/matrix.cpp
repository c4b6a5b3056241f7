// tangent-matrix --out DIR [--scene PATH.gltf|crowd:N] [--rows rows.json] [--materials DIR]
//                [--baseline DIR] [--tolerance RMSE] [--size WxH] [--frames N]
// The fallback matrix on any scene, for a game's CI (DESIGN §9): one fresh tangent-demo process
// per emulated driver row (our mask, Mesa's overrides, or a core-profile context), then
// DIR/matrix.json (per row: tier and reason per material, passes, frame ms, RMSE against the best
// row, how the environment is drawn), DIR/<row>.png and a labelled DIR/contact_sheet.png. With
// --baseline it exits 1 when a row's image moved more than the tolerance from the baseline's, or a
// material's tier changed, and names those rows. Everything is written into a temporary directory
// renamed to DIR at the end: a row that cannot run leaves no half-written DIR.
#include <tangent/image.hpp>

#include <OpenImageIO/imagebufalgo.h>
#include <nlohmann/json.hpp>

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <charconv>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

extern char** environ;

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

struct Row {
    std::string name;
    std::map<std::string, std::string> env;  // what the row sets for its process
};

struct Args {
    std::string out, scene, rows, materials, baseline;
    double tolerance = 0.01;
    std::string size = "320x180";
    int frames = 6;
};

struct Failure {
    int code;  // 2: bad input (flags, rows.json), 1: a row could not run, the baseline moved
    std::string message;
};

const char* const kUsage =
    "usage: tangent-matrix --out DIR [--scene PATH.gltf|crowd:N] [--rows rows.json] [--materials "
    "DIR]\n"
    "                      [--baseline DIR] [--tolerance RMSE] [--size WxH] [--frames N]\n";

// The variables a row may set; every other TANGENT_* or MESA_* override is cleared for rows.
const char* const kRowVariables[] = {"TANGENT_DISABLE_EXTENSIONS", "TANGENT_MAX_GL_VERSION",
                                     "TANGENT_MAX_TEXTURE_UNITS",  "TANGENT_TECHNIQUE",
                                     "TANGENT_GL_PROFILE",         "MESA_GL_VERSION_OVERRIDE",
                                     "MESA_EXTENSION_OVERRIDE"};

// DESIGN §9's built-in rows, through the mask (the same on every driver), and a core profile.
std::vector<Row> builtin_rows() {
    const std::string no_glsl = "GL_ARB_shader_objects";
    return {
        {"full", {}},
        {"no_glsl", {{"TANGENT_DISABLE_EXTENSIONS", no_glsl}}},
        {"no_glsl_no_dot3", {{"TANGENT_DISABLE_EXTENSIONS", no_glsl + ",GL_ARB_texture_env_dot3"}}},
        {"gl11",
         {{"TANGENT_MAX_GL_VERSION", "1.1"},
          {"TANGENT_DISABLE_EXTENSIONS",
           "GL_ARB_multitexture,GL_ARB_texture_cube_map,"
           "GL_ARB_texture_env_combine,GL_ARB_texture_env_dot3,GL_ARB_vertex_buffer_object," +
               no_glsl}}},
        {"units2", {{"TANGENT_MAX_TEXTURE_UNITS", "2"}, {"TANGENT_DISABLE_EXTENSIONS", no_glsl}}},
        {"units3", {{"TANGENT_MAX_TEXTURE_UNITS", "3"}, {"TANGENT_DISABLE_EXTENSIONS", no_glsl}}},
        {"core_profile", {{"TANGENT_GL_PROFILE", "core"}}},
    };
}

// One row of rows.json: {"name": "...", "disable_extensions": [...], "max_gl_version": "1.3",
// "max_texture_units": 2, "technique": "dot3", "profile": "core", "mesa_gl_version": "1.3",
// "mesa_extensions": "-GL_ARB_shader_objects"}. The values are checked by the demo itself.
std::optional<Failure> parse_row(const json& j, std::size_t index, Row& row) {
    const std::string where = "rows.json: row " + std::to_string(index);
    if (!j.is_object() || !j.contains("name") || !j["name"].is_string()) {
        return Failure{2, where + ": needs a \"name\" string"};
    }
    row.name = j["name"];
    const std::string at = "rows.json: row '" + row.name + "'";
    if (row.name.empty() ||
        row.name.find_first_not_of(
            "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-") !=
            std::string::npos) {
        return Failure{2, at + ": the name may hold only letters, digits, '_' and '-'"};
    }
    const std::map<std::string, const char*> strings = {
        {"max_gl_version", "TANGENT_MAX_GL_VERSION"},
        {"technique", "TANGENT_TECHNIQUE"},
        {"profile", "TANGENT_GL_PROFILE"},
        {"mesa_gl_version", "MESA_GL_VERSION_OVERRIDE"},
        {"mesa_extensions", "MESA_EXTENSION_OVERRIDE"}};
    for (const auto& [key, value] : j.items()) {
        if (key == "name") {
            continue;
        }
        if (auto s = strings.find(key); s != strings.end() && value.is_string()) {
            row.env[s->second] = value.get<std::string>();
        } else if (key == "max_texture_units" && value.is_number_integer()) {
            row.env["TANGENT_MAX_TEXTURE_UNITS"] = std::to_string(value.get<int>());
        } else if (key == "disable_extensions" && value.is_array()) {
            std::string list;
            for (const json& e : value) {
                if (!e.is_string()) {
                    return Failure{2, at + ": disable_extensions holds a non-string"};
                }
                list.append(list.empty() ? "" : ",").append(e.get<std::string>());
            }
            row.env["TANGENT_DISABLE_EXTENSIONS"] = list;
        } else {
            return Failure{2, at + ": unknown key or wrong type '" + key + "'"};
        }
    }
    return std::nullopt;
}

std::optional<Failure> load_rows(const std::string& path, std::vector<Row>& rows) {
    std::ifstream in(path);
    if (!in) {
        return Failure{2, "--rows: cannot read " + path};
    }
    const json j = json::parse(in, nullptr, false);
    if (j.is_discarded() || !j.is_array() || j.empty()) {
        return Failure{2, path + ": not a JSON array of rows"};
    }
    for (std::size_t i = 0; i < j.size(); ++i) {
        Row row;
        if (auto f = parse_row(j[i], i, row)) {
            return f;
        }
        for (const Row& r : rows) {
            if (r.name == row.name) {
                return Failure{2, path + ": row '" + row.name + "' twice"};
            }
        }
        rows.push_back(std::move(row));
    }
    return std::nullopt;
}

std::optional<Failure> parse_args(int argc, char** argv, Args& a) {
    for (int i = 1; i < argc; ++i) {
        const std::string flag = argv[i];
        if (i + 1 >= argc) {
            return Failure{2, flag + ": missing value"};
        }
        const std::string v = argv[++i];
        if (flag == "--out") {
            a.out = v;
        } else if (flag == "--scene") {
            a.scene = v;
        } else if (flag == "--rows") {
            a.rows = v;
        } else if (flag == "--materials") {
            a.materials = v;
        } else if (flag == "--baseline") {
            a.baseline = v;
        } else if (flag == "--size") {
            a.size = v;
        } else if (flag == "--tolerance" || flag == "--frames") {
            double d = 0.0;
            auto [p, ec] = std::from_chars(v.data(), v.data() + v.size(), d);
            if (ec != std::errc{} || p != v.data() + v.size() || d < 0.0 ||
                (flag == "--frames" && (d < 1.0 || d > 10000.0 || d != int(d)))) {
                return Failure{2, flag + ": '" + v + "' is not a valid value"};
            }
            if (flag == "--tolerance") {
                a.tolerance = d;
            } else {
                a.frames = int(d);
            }
        } else {
            return Failure{2, "unknown flag '" + flag + "'"};
        }
    }
    if (a.out.empty()) {
        return Failure{2, "--out DIR is required"};
    }
    return std::nullopt;
}

// The row's environment: this process's, without any override, plus the row's own.
std::vector<std::string> row_environment(const Row& row) {
    std::vector<std::string> env;
    for (char** e = environ; *e; ++e) {
        const std::string var(*e);
        bool cleared = var.rfind("TANGENT_DISABLE_WORKAROUNDS=", 0) == 0;
        for (const char* name : kRowVariables) {
            cleared = cleared || var.rfind(std::string(name) + "=", 0) == 0;
        }
        if (!cleared) {
            env.push_back(var);
        }
    }
    for (const auto& [k, v] : row.env) {
        env.push_back(k + "=" + v);
    }
    return env;
}

// Runs tangent-demo for one row, its output into DIR/<row>.log; returns its exit code.
int run_row(const Args& a, const Row& row, const fs::path& dir, const fs::path& demo) {
    std::vector<std::string> args = {demo.string(),  "--headless",
                                     "--frames",     std::to_string(a.frames),
                                     "--size",       a.size,
                                     "--screenshot", (dir / (row.name + ".png")).string(),
                                     "--report",     (dir / (row.name + ".report.json")).string()};
    if (!a.scene.empty()) {
        args.insert(args.end(), {"--scene", a.scene});
    }
    if (!a.materials.empty()) {
        args.insert(args.end(), {"--materials", a.materials});
    }
    const std::vector<std::string> env = row_environment(row);
    std::vector<char*> argv, envp;
    for (const std::string& s : args) {
        argv.push_back(const_cast<char*>(s.c_str()));
    }
    for (const std::string& s : env) {
        envp.push_back(const_cast<char*>(s.c_str()));
    }
    argv.push_back(nullptr);
    envp.push_back(nullptr);
    posix_spawn_file_actions_t io;
    posix_spawn_file_actions_init(&io);
    const std::string log = (dir / (row.name + ".log")).string();
    posix_spawn_file_actions_addopen(&io, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_adddup2(&io, 1, 2);
    pid_t pid = 0;
    const int spawned = posix_spawn(&pid, argv[0], &io, nullptr, argv.data(), envp.data());
    posix_spawn_file_actions_destroy(&io);
    if (spawned != 0) {
        return 127;
    }
    int status = 0;
    waitpid(pid, &status, 0);
    return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

// The last line of a row's log that says what went wrong.
std::string last_error(const fs::path& log) {
    std::ifstream in(log);
    std::string line, last;
    while (std::getline(in, line)) {
        if (line.find("tangent-demo:") != std::string::npos) {
            last = line;
        }
    }
    return last.empty() ? "(no message)" : last;
}

int tier_rank(const std::string& t) {
    return t == "perpixel" ? 2 : t == "dot3" ? 1 : 0;
}

// The row's record from its demo report.
json row_record(const Row& row, const fs::path& dir) {
    std::ifstream in(dir / (row.name + ".report.json"));
    const json r = json::parse(in);
    json materials = json::array();
    int rank = 0;
    for (const json& m : r["materials"]) {
        materials.push_back({{"name", m["name"]},
                             {"technique", m["technique"]},
                             {"reason", m["reason"]},
                             {"passes", m["passes"]}});
        rank += tier_rank(m["technique"]);
    }
    // The environment as the row draws it: its items and passes, and how it reflects (the cube
    // map, or the ambient specular term where the row has no cube maps; "none" without one).
    const bool env = r.contains("environment");
    const bool cube = r["capabilities"]["active"]["features"].value("texture_cube_map", false);
    const json environment = {{"items", r["stats"].value("environment_items", 0)},
                              {"passes", r["stats"].value("environment_passes", 0)},
                              {"reflection", !env   ? "none"
                                             : cube ? "cube map"
                                                    : "ambient specular"}};
    return {{"name", row.name},
            {"env", row.env},
            {"environment", environment},
            {"image", row.name + ".png"},
            {"profile", r["capabilities"]["supported"].value("profile", "compatibility")},
            {"materials", materials},
            {"passes", r["stats"]["passes"]},
            {"frame_ms", r["frame_ms"]["median"]},
            {"gl_errors", r["gl_errors"]},
            {"rank", rank}};
}

tangent::Image8 image(const fs::path& p) {
    auto img = tangent::load_image8(p.string());
    return img ? std::move(img).value() : tangent::Image8{};
}

// RMSE of each row against the best one (the most capable tiers; the first of equals).
void compare_rows(json& rows, const fs::path& dir) {
    std::size_t best = 0;
    for (std::size_t i = 1; i < rows.size(); ++i) {
        best = rows[i]["rank"].get<int>() > rows[best]["rank"].get<int>() ? i : best;
    }
    const tangent::Image8 best_image = image(dir / rows[best]["image"].get<std::string>());
    for (json& row : rows) {
        const tangent::Image8 img = image(dir / row["image"].get<std::string>());
        row["rmse_vs_best"] = tangent::compare_images(img, best_image).rmse;
        row["best_row"] = rows[best]["name"];
    }
}

// The row images in a grid, each under a label (row name, tiers), through OpenImageIO.
void contact_sheet(const json& rows, const fs::path& dir) {
    const int cols = std::min<int>(3, int(rows.size()));
    const tangent::Image8 first = image(dir / rows[0]["image"].get<std::string>());
    const int w = first.width, h = first.height, label = 34;
    const int nrows = int((rows.size() + std::size_t(cols) - 1) / std::size_t(cols));
    OIIO::ImageBuf sheet(OIIO::ImageSpec(cols * w, nrows * (h + label), 3, OIIO::TypeDesc::UINT8));
    const float grey[3] = {0.15f, 0.15f, 0.17f};
    OIIO::ImageBufAlgo::fill(sheet, grey);
    const std::string font = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";
    const bool have_font = fs::exists(font);
    if (!have_font) {
        std::cerr << "tangent-matrix: no " << font
                  << " (fonts-dejavu-core): the contact sheet is unlabelled\n";
    }
    for (std::size_t i = 0; i < rows.size(); ++i) {
        const int x = int(i % std::size_t(cols)) * w, y = int(i / std::size_t(cols)) * (h + label);
        OIIO::ImageBuf tile((dir / rows[i]["image"].get<std::string>()).string());
        OIIO::ImageBufAlgo::paste(sheet, x, y + label, 0, 0, tile);
        std::string tiers;
        for (const json& m : rows[i]["materials"]) {
            tiers.append(tiers.empty() ? "" : " ").append(m["technique"].get<std::string>());
        }
        if (have_font) {
            const float white[3] = {1.0f, 1.0f, 1.0f};
            OIIO::ImageBufAlgo::render_text(sheet, x + 4, y + 14,
                                            rows[i]["name"].get<std::string>(), 13, font, white);
            OIIO::ImageBufAlgo::render_text(sheet, x + 4, y + 29, tiers, 11, font, white);
        }
    }
    sheet.write((dir / "contact_sheet.png").string());
}

// Names every row whose image moved more than the tolerance or whose tiers changed.
std::vector<std::string> moved_rows(const json& rows, const Args& a, const fs::path& dir) {
    std::ifstream in(fs::path(a.baseline) / "matrix.json");
    const json base = json::parse(in, nullptr, false);
    if (base.is_discarded() || !base.contains("rows")) {
        return {"--baseline: no readable " + (fs::path(a.baseline) / "matrix.json").string()};
    }
    std::vector<std::string> moved;
    for (const json& row : rows) {
        const std::string name = row["name"];
        const json* old = nullptr;
        for (const json& b : base["rows"]) {
            old = b["name"] == name ? &b : old;
        }
        if (!old) {
            moved.push_back(std::string(name).append(" (not in the baseline)"));
            continue;
        }
        std::string why;
        for (std::size_t m = 0; m < row["materials"].size() && m < (*old)["materials"].size();
             ++m) {
            const json& now = row["materials"][m];
            const json& then = (*old)["materials"][m];
            if (now["technique"] != then["technique"]) {
                why += " tier of '" + now["name"].get<std::string>() + "' " +
                       then["technique"].get<std::string>() + " -> " +
                       now["technique"].get<std::string>();
            }
        }
        const double rmse = tangent::compare_images(image(dir / (name + ".png")),
                                                    image(fs::path(a.baseline) / (name + ".png")))
                                .rmse;
        if (rmse > a.tolerance) {
            std::ostringstream s;
            s << " rmse " << rmse << " > " << a.tolerance;
            why += s.str();
        }
        if (!why.empty()) {
            moved.push_back(name + " (" + why.substr(1) + ")");
        }
    }
    return moved;
}

// Runs every row into `tmp`; a failure names the row.
std::optional<Failure> run_rows(const Args& a, const std::vector<Row>& rows, const fs::path& tmp,
                                json& records) {
    const fs::path demo = fs::read_symlink("/proc/self/exe").parent_path() / "tangent-demo";
    for (const Row& row : rows) {
        const int rc = run_row(a, row, tmp, demo);
        std::cout << "row " << row.name << ": " << (rc == 0 ? "ok" : "failed") << "\n";
        if (rc != 0) {
            return Failure{rc == 2 ? 2 : 1, "row '" + row.name + "': tangent-demo exited " +
                                                std::to_string(rc) + ": " +
                                                last_error(tmp / (row.name + ".log"))};
        }
        records.push_back(row_record(row, tmp));
    }
    return std::nullopt;
}

std::optional<Failure> run(const Args& a) {
    std::vector<Row> rows = builtin_rows();
    if (!a.rows.empty()) {
        rows.clear();
        if (auto f = load_rows(a.rows, rows)) {
            return f;
        }
    }
    const fs::path out = fs::absolute(a.out);
    const fs::path tmp = out.string() + ".tmp-" + std::to_string(getpid());
    fs::remove_all(tmp);
    fs::create_directories(tmp);
    json records = json::array();
    if (auto f = run_rows(a, rows, tmp, records)) {
        fs::remove_all(tmp);
        return f;
    }
    compare_rows(records, tmp);
    contact_sheet(records, tmp);
    const json matrix = {{"scene", a.scene.empty() ? "built-in three spheres" : a.scene},
                         {"size", a.size},
                         {"frames", a.frames},
                         {"rows", records}};
    std::ofstream(tmp / "matrix.json") << matrix.dump(2) << "\n";
    fs::remove_all(out);
    fs::rename(tmp, out);
    for (const json& r : records) {
        std::printf("%-20s rmse vs %s %.4f  %6.2f ms  %d passes\n",
                    r["name"].get<std::string>().c_str(), r["best_row"].get<std::string>().c_str(),
                    r["rmse_vs_best"].get<double>(), r["frame_ms"].get<double>(),
                    r["passes"].get<int>());
    }
    if (!a.baseline.empty()) {
        const std::vector<std::string> moved = moved_rows(records, a, out);
        if (!moved.empty()) {
            std::string list;
            for (const std::string& m : moved) {
                list.append("\n  ").append(m);
            }
            return Failure{1, std::to_string(moved.size()) + " row(s) moved from the baseline " +
                                  a.baseline + ":" + list};
        }
        std::cout << "every row within " << a.tolerance << " of " << a.baseline << "\n";
    }
    return std::nullopt;
}

}  // namespace

int main(int argc, char** argv) {
    Args a;
    if (argc == 2 && std::string(argv[1]) == "--help") {
        std::cout << kUsage;
        return 0;
    }
    auto failure = parse_args(argc, argv, a);
    if (!failure) {
        try {
            failure = run(a);
        } catch (const std::exception& e) {
            failure = Failure{1, e.what()};
        }
    }
    if (failure) {
        std::cerr << "tangent-matrix: " << failure->message << "\n"
                  << (failure->code == 2 ? kUsage : "");
        return failure->code;
    }
    return 0;
}
