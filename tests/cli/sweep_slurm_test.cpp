// `acumen-cli sweep --slurm` on a real single-node Slurm cluster on 127.0.0.1: munged,
// slurmctld and slurmd started here with a generated slurm.conf in a temporary directory, and
// stopped by PID at the end. A 40-run sweep goes through sbatch; the collected rows equal the
// local sweep's bit for bit. Skipped, with the reason, only where Slurm cannot start.
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "tests/cli/cli_support.h"

namespace fs = std::filesystem;

namespace {

using cli_test::slurp;

bool executable(const std::string& p) {
  return access(p.c_str(), X_OK) == 0;
}

// A TCP port nobody listens on now.
int freePort() {
  int s = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  bind(s, reinterpret_cast<sockaddr*>(&a), sizeof a);
  socklen_t n = sizeof a;
  getsockname(s, reinterpret_cast<sockaddr*>(&a), &n);
  close(s);
  return ntohs(a.sin_port);
}

pid_t start(const std::vector<std::string>& argv, const fs::path& log) {
  pid_t pid = fork();
  if (pid == 0) {
    setpgid(0, 0);  // away from the test's Ctrl-C
    FILE* f = std::fopen(log.c_str(), "w");
    if (f) {
      dup2(fileno(f), 1);
      dup2(fileno(f), 2);
    }
    std::vector<char*> args;
    for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    execv(args[0], args.data());
    _exit(127);
  }
  return pid;
}

std::string run(const std::string& cmd, int* code = nullptr) {
  std::string out;
  FILE* f = popen(cmd.c_str(), "r");
  char buf[4096];
  for (size_t n; f && (n = std::fread(buf, 1, sizeof buf, f)) > 0;) out.append(buf, n);
  int rc = f ? pclose(f) : -1;
  if (code) *code = WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
  return out;
}

std::vector<std::string> lines(const std::string& s) {
  std::vector<std::string> out;
  std::istringstream in(s);
  for (std::string l; std::getline(in, l);) out.push_back(l.substr(0, l.rfind(',')));
  return out;  // each without its last cell (the wall time)
}

class SlurmCluster : public ::testing::Test {
 protected:
  fs::path dir;
  std::vector<pid_t> pids;  // munged, slurmctld, slurmd: stopped by PID in TearDown
  std::string conf, why;

  bool up() {
    for (const char* p : {"/usr/sbin/munged", "/usr/sbin/slurmctld", "/usr/sbin/slurmd",
                          "/usr/bin/sbatch", "/usr/bin/sinfo"})
      if (!executable(p)) {
        why = std::string("Slurm is not installed here (") + p +
              " missing; scripts/install-deps.sh installs it)";
        return false;
      }
    if (geteuid() != 0) {
      why = "slurmd must run as root to start jobs; this test is not root";
      return false;
    }
    dir = fs::path(ACUMEN_BINARY_DIR) / "cli_sweep_slurm_tmp" / std::to_string(getpid());
    fs::remove_all(dir);
    fs::create_directories(dir / "state");
    fs::create_directories(dir / "spool");
    for (const fs::path& p : {dir, dir.parent_path()})  // ours: munged refuses sockets in
      chmod(p.c_str(), 0755);                           // group- or world-writable dirs
    {
      std::ofstream key(dir / "munge.key", std::ios::binary);
      std::ifstream rnd("/dev/urandom", std::ios::binary);
      char b[1024];
      rnd.read(b, sizeof b);
      key.write(b, sizeof b);
    }
    chmod((dir / "munge.key").c_str(), 0400);
    const std::string d = dir.string();
    pids.push_back(start({"/usr/sbin/munged", "-F", "-f", "--socket=" + d + "/munge.sock",
                          "--key-file=" + d + "/munge.key", "--pid-file=" + d + "/munged.pid",
                          "--seed-file=" + d + "/munged.seed", "--log-file=" + d + "/munged.log"},
                         dir / "munged.out"));
    char host[256] = {};
    gethostname(host, sizeof host - 1);
    std::string h = host;
    h = h.substr(0, h.find('.'));
    conf = d + "/slurm.conf";
    std::ofstream c(conf);
    c << "ClusterName=acumentest\nSlurmctldHost=" << h << "(127.0.0.1)\n"
      << "SlurmctldPort=" << freePort() << "\nSlurmdPort=" << freePort() << "\n"
      << "AuthType=auth/munge\nAuthInfo=socket=" << d << "/munge.sock\nCredType=cred/munge\n"
      << "SlurmUser=root\nSlurmdUser=root\nStateSaveLocation=" << d << "/state\n"
      << "SlurmdSpoolDir=" << d << "/spool\nSlurmctldPidFile=" << d << "/slurmctld.pid\n"
      << "SlurmdPidFile=" << d << "/slurmd.pid\nProctrackType=proctrack/linuxproc\n"
      << "TaskPlugin=task/none\nSchedulerType=sched/builtin\nSelectType=select/cons_tres\n"
      << "SelectTypeParameters=CR_CPU\nReturnToService=2\nMpiDefault=none\n"
      << "JobAcctGatherType=jobacct_gather/none\nAccountingStorageType=accounting_storage/none\n"
      << "NodeName=" << h << " NodeAddr=127.0.0.1 CPUs=2 State=UNKNOWN\n"
      << "PartitionName=debug Nodes=ALL Default=YES MaxTime=INFINITE State=UP\n";
    c.close();
    for (int i = 0; i < 100 && !fs::exists(dir / "munge.sock"); ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    if (!fs::exists(dir / "munge.sock")) {
      why = "munged did not start: " + slurp(dir / "munged.out");
      return false;
    }
    pids.push_back(start({"/usr/sbin/slurmctld", "-D", "-f", conf}, dir / "slurmctld.out"));
    pids.push_back(start({"/usr/sbin/slurmd", "-D", "-f", conf}, dir / "slurmd.out"));
    setenv("SLURM_CONF", conf.c_str(), 1);
    for (int i = 0; i < 120; ++i) {
      std::string st = run("sinfo -h -o %T 2>/dev/null");
      if (st.find("idle") != std::string::npos) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(500));
    }
    why = "the loopback cluster did not come up in 60 s:\n" + slurp(dir / "slurmctld.out") +
          slurp(dir / "slurmd.out");
    return false;
  }

  void TearDown() override {
    for (auto it = pids.rbegin(); it != pids.rend(); ++it) {
      kill(*it, SIGTERM);
      int status = 0;
      for (int i = 0; i < 50 && waitpid(*it, &status, WNOHANG) == 0; ++i)
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
      if (waitpid(*it, &status, WNOHANG) == 0) {
        kill(*it, SIGKILL);
        waitpid(*it, &status, 0);
      }
    }
    unsetenv("SLURM_CONF");
  }
};

TEST_F(SlurmCluster, FortyRunsThroughAJobArrayEqualTheLocalSweep) {
  if (!up()) GTEST_SKIP() << why;
  const std::string cli = ACUMEN_CLI;
  const std::string model =
      std::string(ACUMEN_SOURCE_DIR) + "/examples/bouncing_ball_restitution.acm";
  const std::string sweep = " sweep '" + model + "' --set b.e=0.5:0.05:0.95 --set b.h0=1,2,3,4" +
                            " --measure rebound='max(b.apex)' --measure n=\"count(b.h' > 0.5)\"";
  const fs::path plan = dir / "plan";
  int code = 0;
  std::string out = run(
      "'" + cli + "'" + sweep + " --slurm --chunks 4 --plan '" + plan.string() + "' 2>&1", &code);
  ASSERT_EQ(code, 0) << out;
  EXPECT_NE(out.find("submitted job"), std::string::npos) << out;
  EXPECT_NE(out.find("40 runs in 4 array tasks"), std::string::npos) << out;
  bool done = false;
  for (int i = 0; i < 240 && !done; ++i) {
    done = true;
    for (int c = 0; c < 4; ++c)
      done = done && fs::exists(plan / ("chunk-" + std::to_string(c) + ".jsonl"));
    if (!done) std::this_thread::sleep_for(std::chrono::milliseconds(500));
  }
  ASSERT_TRUE(done) << run("squeue 2>&1") << slurp(dir / "slurmctld.out");
  const fs::path merged = dir / "merged.csv", local = dir / "local.csv";
  out = run(
      "'" + cli + "' sweep --collect '" + plan.string() + "' --out '" + merged.string() + "' 2>&1",
      &code);
  ASSERT_EQ(code, 0) << out;
  EXPECT_NE(out.find("runs: 40 of 40"), std::string::npos) << out;
  run("'" + cli + "'" + sweep + " --quiet --out '" + local.string() + "'", &code);
  ASSERT_EQ(code, 0);
  auto a = lines(slurp(merged)), b = lines(slurp(local));
  ASSERT_EQ(a.size(), 41u);
  EXPECT_EQ(a, b);
}

}  // namespace
