// Replays one finding through one granflow command, as a user would meet it,
// and checks what the program must give: its exit code, a one-line message
// (exactly), a bounded time and a bounded memory (the largest resident size of
// granflow and of the children it forked, from wait4).
//   replay_finding GRANFLOW TABLE ID
// TABLE (tests/fuzz/findings/expected.tsv) has one row per finding and
// command, tab-separated: ID FILE AS COMMAND EXIT MESSAGE, FILE relative to
// the table's folder; '#' starts a comment line.
// AS: how the file is handed over, copied into a scratch folder:
//   run        as R.h5, to `granflow COMMAND R.h5 [OPTIONS]` (energy, analyze,
//              export, snapshot, movie: COMMAND is "export --format xdmf -o {DIR}/x.xdmf")
//   partial    as R.h5.partial, to `granflow run -q --resume R.h5`
//   checkpoint as R.h5.ckpt beside a good R.h5.partial, to the same
//   partial-after-checkpoint  as R.h5.partial beside the good checkpoint of the
//              seed corpus (corpus/run_file/real-killed.ckpt), to the same:
//              what --resume copies from the partial is read after the checkpoint
// MESSAGE may hold {FILE}: the path the command was given (R.h5, R.h5.partial
// or R.h5.ckpt), and {ANY}: any text. Exit 0 when everything holds; 1 with what differed.
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {
constexpr double kSecondsAllowed = 30.0;  // "within seconds": a hang guard, far above the < 1 s these take
constexpr long kKilobytesAllowed = 1L << 20;  // 1 GB

// `pattern` with {ANY} standing for any text (a signal's name differs between
// a plain and a sanitized build).
bool matches(const std::string& text, const std::string& pattern) {
  const std::string any = "{ANY}";
  std::size_t at = 0, from = 0;
  bool first = true;
  while (true) {
    const std::size_t next = pattern.find(any, from);
    const std::string part = pattern.substr(from, next == std::string::npos ? std::string::npos : next - from);
    if (next == std::string::npos) {  // the last part ends the text
      return text.size() >= at + part.size() && text.compare(text.size() - part.size(), part.size(), part) == 0 &&
             (!first || text.size() == part.size());
    }
    const std::size_t found = first ? (text.compare(0, part.size(), part) == 0 ? 0 : std::string::npos) : text.find(part, at);
    if (found == std::string::npos) return false;
    at = found + part.size();
    from = next + any.size();
    first = false;
  }
}

std::string replace_all(std::string s, const std::string& from, const std::string& to) {
  for (std::size_t at = s.find(from); at != std::string::npos; at = s.find(from, at + to.size())) s.replace(at, from.size(), to);
  return s;
}
}  // namespace

int main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: %s GRANFLOW TABLE ID\n", argv[0]);
    return 2;
  }
  const std::string granflow = argv[1], table = argv[2], id = argv[3];
  std::ifstream rows(table);
  std::vector<std::string> row;
  for (std::string line; std::getline(rows, line);) {
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> fields;
    std::stringstream in(line);
    for (std::string f; std::getline(in, f, '\t');) fields.push_back(f);
    if (!fields.empty() && fields[0] == id) row = fields;
  }
  if (row.size() != 6) {
    std::fprintf(stderr, "replay_finding: no row '%s' of 6 fields in %s\n", id.c_str(), table.c_str());
    return 2;
  }
  const std::string finding = (fs::path(table).parent_path() / row[1]).string(), as = row[2], command = row[3];
  const int want_exit = std::atoi(row[4].c_str());
  const fs::path dir = fs::temp_directory_path() / ("granflow-finding-" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string run = (dir / "R.h5").string();
  std::string given;
  std::vector<std::string> args{granflow};
  if (as == "run") {
    // COMMAND is the subcommand and then its options, which go after the file;
    // {DIR} in them is the scratch folder (for -o).
    fs::copy_file(finding, run);
    given = run;
    std::stringstream words(command);
    std::string w;
    words >> w;
    args.insert(args.end(), {w, run});
    while (words >> w) args.push_back(replace_all(w, "{DIR}", dir.string()));
  } else if (as == "partial-after-checkpoint") {
    given = run + ".partial";
    fs::copy_file(fs::path(table).parent_path() / "../corpus/run_file/real-killed.ckpt", run + ".ckpt");
    fs::copy_file(finding, given);
    args.insert(args.end(), {"run", "-q", "--resume", run});
  } else if (as == "partial" || as == "checkpoint") {
    given = as == "partial" ? run + ".partial" : run + ".ckpt";
    if (as == "checkpoint") {  // first: a new run removes any checkpoint beside it
      // A good partial beside it, as a killed run leaves: the checkpoint is what is read first.
      const std::string make = granflow + " run -q --set scene.t_end=0.01 --set scene.n_s=5 --set scene.n=3 -o " + run +
                               " >/dev/null 2>&1 && mv " + run + " " + run + ".partial";
      if (std::system(make.c_str()) != 0) {
        std::fprintf(stderr, "replay_finding: cannot make the partial beside the checkpoint\n");
        return 1;
      }
    }
    fs::copy_file(finding, given);
    args.insert(args.end(), {"run", "-q", "--resume", run});
  } else {
    std::fprintf(stderr, "replay_finding: AS must be run, partial, checkpoint or partial-after-checkpoint, not '%s'\n",
                 as.c_str());
    return 2;
  }
  const std::string want_message = replace_all(row[5], "{FILE}", given);
  std::ifstream before_in(given, std::ios::binary);
  const std::string before((std::istreambuf_iterator<char>(before_in)), std::istreambuf_iterator<char>());

  const std::string err = (dir / "stderr.txt").string();
  const auto t0 = std::chrono::steady_clock::now();
  const pid_t pid = fork();
  if (pid == 0) {
    std::freopen(err.c_str(), "w", stderr);
    std::freopen("/dev/null", "w", stdout);
    std::vector<char*> cargs;
    for (auto& a : args) cargs.push_back(a.data());
    cargs.push_back(nullptr);
    execv(cargs[0], cargs.data());
    _exit(127);
  }
  int status = 0;
  rusage use{};
  bool killed = false;
  while (wait4(pid, &status, WNOHANG, &use) == 0) {
    if (std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() > 2 * kSecondsAllowed) {
      kill(pid, SIGKILL);
      wait4(pid, &status, 0, &use);
      killed = true;
      break;
    }
    usleep(5000);
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::ifstream err_in(err);
  std::stringstream got;
  got << err_in.rdbuf();
  std::string message = got.str();
  if (!message.empty() && message.back() == '\n') message.pop_back();
  std::ifstream after_in(given, std::ios::binary);
  const std::string after((std::istreambuf_iterator<char>(after_in)), std::istreambuf_iterator<char>());

  int failed = 0;
  auto check = [&](bool ok, const std::string& what) {
    if (!ok) {
      std::fprintf(stderr, "replay_finding: %s\n", what.c_str());
      ++failed;
    }
  };
  const int code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  check(!killed, "granflow did not end within " + std::to_string(2 * kSecondsAllowed) + " s; killed");
  check(code == want_exit, "exit " + std::to_string(code) + ", expected " + std::to_string(want_exit));
  check(matches(message, want_message), "message\n  got:      " + message + "\n  expected: " + want_message);
  check(message.find('\n') == std::string::npos, "the message is not one line");
  check(seconds < kSecondsAllowed, "took " + std::to_string(seconds) + " s");
  check(use.ru_maxrss < kKilobytesAllowed, "largest resident size " + std::to_string(use.ru_maxrss) + " kB");
  check(after == before, "the file was changed");
  check(as == "run" || !fs::exists(run), "a run file was made");
  for (const auto& e : fs::directory_iterator(dir))  // nothing written beside the inputs
    check(e.path() == run || e.path() == given || e.path() == run + ".ckpt" || e.path() == run + ".partial" ||
              e.path().filename() == "stderr.txt",
          "'" + e.path().filename().string() + "' was written");
  std::printf("replay_finding: %s (%s) via %s %s: exit %d in %.2f s, at most %ld kB resident%s\n", id.c_str(),
              fs::path(finding).filename().c_str(), as.c_str(), command.c_str(), code, seconds, use.ru_maxrss, failed ? " -- FAILED" : "");
  fs::remove_all(dir);
  return failed ? 1 : 0;
}
