// The real window under Xvfb, driven like a person would: the app starts on
// the emulated Falcon (on the simulated clock, so homing does not depend on
// how busy the machine is), a gain is typed into the panel with xdotool (mouse
// click, select, type, Enter), Esc quits. The haptic thread must have the new
// gain, the app must exit 0 with the device at zero force, and its screenshot
// must show the scene beside the panel.
#include <gtest/gtest.h>

#include <chrono>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <thread>

#include <sys/wait.h>
#include <unistd.h>

#include <stb_image.h>

namespace {

namespace fs = std::filesystem;

std::string read_file(const fs::path& p) {
  std::ifstream f(p);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

bool wait_for(const std::function<bool()>& done, double seconds) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < until) {
    if (done()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  return done();
}

int sh(const std::string& command) { return std::system(command.c_str()); }

class XvfbWindow : public ::testing::Test {
 protected:
  void SetUp() override {
    std::ostringstream d;  // (not ":" + to_string: GCC 12 warns falsely about it)
    d << ':' << 70 + getpid() % 200;
    display_ = d.str();
    dir_ = fs::temp_directory_path() / ("falconry_window_" + std::to_string(getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    xvfb_ = fork();
    if (xvfb_ == 0) {
      const std::string log = (dir_ / "xvfb.log").string();
      freopen(log.c_str(), "w", stderr);
      execlp("Xvfb", "Xvfb", display_.c_str(), "-screen", "0", "1280x800x24", "-nolisten", "tcp", nullptr);
      _exit(127);
    }
    ASSERT_GT(xvfb_, 0);
    ASSERT_TRUE(wait_for([&] { return sh("DISPLAY=" + display_ + " xdotool getmouselocation >/dev/null 2>&1") == 0; }, 20))
        << "Xvfb did not start (./scripts/install-deps installs xvfb and xdotool): " << read_file(dir_ / "xvfb.log");
  }
  void TearDown() override {
    if (xvfb_ > 0) {
      kill(xvfb_, SIGTERM);
      waitpid(xvfb_, nullptr, 0);
    }
    fs::remove_all(dir_);
  }
  std::string xdotool(const std::string& args) const { return "DISPLAY=" + display_ + " xdotool " + args; }

  std::string display_;
  fs::path dir_;
  pid_t xvfb_ = -1;
};

TEST_F(XvfbWindow, AGainTypedIntoThePanelReachesTheHapticThreadAndEscExitsAtZeroForce) {
  const fs::path map = dir_ / "map.txt", shot = dir_ / "shot.png", log = dir_ / "log.txt", rc = dir_ / "rc";
  // (under AddressSanitizer: Mesa's GLX driver, which GLFW unloads at exit,
  // leaves allocations LeakSanitizer can no longer attribute; memory errors
  // are still caught)
  const std::string app = std::string("ASAN_OPTIONS=${ASAN_OPTIONS:-}:detect_leaks=0 DISPLAY=") + display_ + " '" FALCONRY_BINARY "' --device emulated --clock simulated --out '" +
                          dir_.string() + "' --ui-map '" + map.string() + "' --screenshot '" + shot.string() + "'";
  ASSERT_EQ(sh("sh -c \"" + app + " > '" + log.string() + "' 2>&1; echo \\$? > '" + rc.string() + "'\" &"), 0);
  ASSERT_TRUE(wait_for([&] { return fs::exists(map); }, 60)) << read_file(log);
  // running (homed) before typing, so the loop is there to take the gain
  ASSERT_TRUE(wait_for([&] { return fs::exists(map) && read_file(map).find("clear_fault") != std::string::npos; }, 60))
      << read_file(log);

  std::map<std::string, std::array<float, 4>> widgets;
  std::istringstream lines(read_file(map));
  std::string name;
  std::array<float, 4> r{};
  while (lines >> name >> r[0] >> r[1] >> r[2] >> r[3]) widgets[name] = r;
  ASSERT_TRUE(widgets.count("param.stiffness_N_m")) << read_file(map);
  // no window manager here: give the window the input focus as one would
  EXPECT_EQ(sh(xdotool("search --name '^Falconry$' windowfocus --sync")), 0);
  const auto f = widgets["param.stiffness_N_m"];
  const int x = static_cast<int>(f[0] + 0.5f * f[2]), y = static_cast<int>(f[1] + 0.5f * f[3]);
  EXPECT_EQ(sh(xdotool("mousemove " + std::to_string(x) + " " + std::to_string(y) + " click 1")), 0);
  std::this_thread::sleep_for(std::chrono::milliseconds(400));
  EXPECT_EQ(sh(xdotool("key ctrl+a")), 0);
  EXPECT_EQ(sh(xdotool("type --delay 60 1234")), 0);
  // held for a while, as a finger does: ImGui 1.86 polls key state once a frame
  EXPECT_EQ(sh(xdotool("keydown Return sleep 0.25 keyup Return")), 0);
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  // off the panel, so Esc is not taken by a text field
  EXPECT_EQ(sh(xdotool("mousemove 300 400 key Escape")), 0);
  ASSERT_TRUE(wait_for([&] { return fs::exists(rc) && !read_file(rc).empty(); }, 60)) << read_file(log);

  const std::string out = read_file(log);
  EXPECT_EQ(std::atoi(read_file(rc).c_str()), 0) << out;
  EXPECT_NE(out.find("haptic thread: stiffness_N_m=1234 "), std::string::npos) << out;
  EXPECT_NE(out.find("device left at zero force: |F| = 0 N, |tau| = 0 N m"), std::string::npos) << out;

  // the screenshot: the scene (grey floor, blue wall) left, the panel right
  int w = 0, h = 0, n = 0;
  unsigned char* px = stbi_load(shot.string().c_str(), &w, &h, &n, 3);
  ASSERT_NE(px, nullptr) << "no screenshot at " << shot;
  ASSERT_EQ(w, 1280);
  ASSERT_EQ(h, 800);
  auto at = [&](int px_x, int px_y) {
    const unsigned char* p = px + 3 * (px_y * w + px_x);
    return std::array<int, 3>{p[0], p[1], p[2]};
  };
  int floor = 0, wall = 0;
  for (int yy = 0; yy < h; yy += 8)
    for (int xx = 0; xx < 800; xx += 8) {
      const auto c = at(xx, yy);
      floor += c[0] > 150 && std::abs(c[0] - c[1]) < 15 && std::abs(c[1] - c[2]) < 15;
      wall += c[2] > c[0] + 30 && c[2] > 100;
    }
  EXPECT_GT(floor, 500) << "the floor";
  EXPECT_GT(wall, 200) << "the wall";
  // the panel: ImGui's dark window background with its title bar at the top
  // (sampled in its left margin, where no widget reaches however the rows grow)
  const auto bg = at(864, 700);
  EXPECT_LT(bg[0] + bg[1] + bg[2], 120) << "panel background";
  const float p0 = widgets["panel"][0];
  EXPECT_NEAR(p0, 860.0f, 1.0f);
  stbi_image_free(px);
}

// The teleoperation master's window over a slave on loopback DDS: --record
// keeps every tick from when the loop runs to the window's close, the link's
// columns with them, and says how many rows it wrote.
TEST_F(XvfbWindow, ATeleopMastersWindowRecordsEveryTickWithTheLink) {
  const fs::path log = dir_ / "master.txt", slave_log = dir_ / "slave.txt", csv = dir_ / "teleop_master.csv";
  const std::string domain = std::to_string(1 + getpid() % 200);
  std::string ns = "w";  // (appended: GCC 12 warns falsely about "w" + to_string)
  ns.append(std::to_string(getpid()));
  const std::string link = " --loopback --domain " + domain + " --namespace " + ns;
  // the slave ends by itself after 40 s, or when the master has gone (below)
  ASSERT_EQ(sh("'" FALCONRY_BINARY "' teleop slave" + link + " --duration 40 --out '" + (dir_ / "slave").string() +
               "' > '" + slave_log.string() + "' 2>&1 &"),
            0);
  const std::string master = std::string("ASAN_OPTIONS=${ASAN_OPTIONS:-}:detect_leaks=0 DISPLAY=") + display_ +
                             " '" FALCONRY_BINARY "' teleop master" + link +
                             " --device emulated-dual-falcon --frames 400 --record --out '" + dir_.string() + "' > '" +
                             log.string() + "' 2>&1";
  const int code = sh(master);
  // ([n]: the pattern does not match the shell that runs pkill)
  sh("pkill -TERM -f '[n]amespace " + ns + "'");
  const std::string out = read_file(log);
  EXPECT_EQ(WEXITSTATUS(code), 0) << out;
  EXPECT_NE(out.find("window: recording every tick to " + csv.string()), std::string::npos) << out;
  const std::size_t at = out.find("wrote ");
  ASSERT_NE(at, std::string::npos) << out;
  const long rows = std::atol(out.c_str() + at + 6);
  EXPECT_GT(rows, 100) << out;
  // every row it says it wrote is in the file (and the header), the link's columns among them
  std::ifstream f(csv);
  std::string header, line;
  ASSERT_TRUE(std::getline(f, header)) << out;
  EXPECT_NE(header.find("link_up"), std::string::npos) << header;
  std::size_t column = 0;
  for (std::size_t i = 0; i < header.find("link_up"); ++i) column += header[i] == ',';
  long n = 0, up = 0;
  while (std::getline(f, line)) {
    ++n;
    std::stringstream cells(line);
    std::string cell;
    for (std::size_t i = 0; i <= column && std::getline(cells, cell, ','); ++i) {
    }
    up += cell == "1";
  }
  EXPECT_EQ(n, rows);
  EXPECT_GT(up, 0) << "the slave answered in none of the rows";
}

}  // namespace
