// Killing the process in the middle of a save leaves the previous file intact: a helper
// process saves two big graphs over one file in a loop; it is SIGKILLed at random moments,
// many times, and after every kill the file must parse and equal one of the two graphs.
#include <QtTest>

#include <chrono>
#include <fstream>
#include <csignal>
#include <random>

#include <fcntl.h>
#include <poll.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "big_graph.h"
#include "budget.h"
#include "corpus.h"
#include "pyrograph/nodes/preset.h"

using namespace pyro::reliability;
namespace nodes = pyro::nodes;

namespace {

constexpr int kNodesPerType = 400;

struct Child {
    pid_t pid = -1;
    int out = -1;  // read end of the child's stdout
};

Child spawnSaver(const fs::path& file) {
    int fds[2];
    if (pipe(fds) != 0) return {};
    const std::string helper = PYROGRAPH_SAVE_LOOP_PATH;
    const std::string perType = std::to_string(kNodesPerType);
    const pid_t pid = fork();
    if (pid == 0) {
        dup2(fds[1], STDOUT_FILENO);
        close(fds[0]);
        close(fds[1]);
        execl(helper.c_str(), helper.c_str(), file.c_str(), perType.c_str(), static_cast<char*>(nullptr));
        _exit(127);
    }
    close(fds[1]);
    return {pid, fds[0]};
}

// Waits (up to a minute: beyond that the helper is hung) for the helper's "ready" line.
bool waitReady(int fd) {
    std::string got;
    while (got.find("ready\n") == std::string::npos) {
        pollfd p{fd, POLLIN, 0};
        if (poll(&p, 1, 60000) <= 0) return false;
        char buf[64];
        const ssize_t n = read(fd, buf, sizeof buf);
        if (n <= 0) return false;
        got.append(buf, std::size_t(n));
    }
    return true;
}

std::vector<fs::path> strayFiles(const fs::path& dir, const fs::path& keep) {
    std::vector<fs::path> out;
    for (const auto& e : fs::directory_iterator(dir))
        if (e.path() != keep) out.push_back(e.path());
    return out;
}

}  // namespace

class AtomicSaveTest : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void killingTheProcessInTheMiddleOfASaveLeavesThePreviousFileIntact() {
        const fs::path dir = binaryDir() / "reliability-kill-save";
        fs::remove_all(dir);
        fs::create_directories(dir);
        const fs::path file = dir / "graph.json";

        const nodes::Graph oldGraph = bigGraph(kNodesPerType, 0);
        const nodes::Graph newGraph = bigGraph(kNodesPerType, 1);
        QVERIFY(!(oldGraph == newGraph));

        // One save's duration sets the range of kill delays (a distribution, not an assertion).
        const auto t0 = std::chrono::steady_clock::now();
        nodes::savePresetFile(oldGraph, file);
        const auto saveUs = std::chrono::duration_cast<std::chrono::microseconds>(
                                std::chrono::steady_clock::now() - t0).count();
        const auto bytes = fs::file_size(file);
        qInfo("one save writes %llu bytes in about %lld us", static_cast<unsigned long long>(bytes),
              static_cast<long long>(saveUs));
        QVERIFY2(bytes > 500000, "the graph is too small for a kill to land inside a save");

        const int kills = budget(12, 40, 300);
        std::mt19937_64 rng(6);
        std::uniform_int_distribution<long long> delay(0, 3 * std::max<long long>(saveUs, 1000));
        int sawOld = 0, sawNew = 0, strays = 0;
        for (int k = 0; k < kills; ++k) {
            const Child child = spawnSaver(file);
            QVERIFY2(child.pid > 0, "fork failed");
            const bool ready = waitReady(child.out);
            if (ready) usleep(useconds_t(delay(rng)));
            kill(child.pid, SIGKILL);
            int status = 0;
            waitpid(child.pid, &status, 0);
            close(child.out);
            QVERIFY2(ready, "the save helper did not start");
            QVERIFY2(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL,
                     "the save helper ended before it was killed (did a save fail?)");

            nodes::Graph loaded;
            try {
                loaded = nodes::loadPresetFile(file);
            } catch (const std::exception& e) {
                QFAIL(("after kill " + std::to_string(k) + " the file does not load: " + e.what()).c_str());
            }
            const bool isOld = loaded == oldGraph, isNew = loaded == newGraph;
            QVERIFY2(isOld || isNew, ("after kill " + std::to_string(k) + " the file is neither graph").c_str());
            (isOld ? sawOld : sawNew)++;
            // A kill between writing and renaming may leave the temporary file; it must not
            // be the user's file, and it is cleaned here so each round starts alike.
            for (const auto& p : strayFiles(dir, file)) {
                ++strays;
                fs::remove_all(p);
            }
        }
        qInfo("%d kills: file held the old graph %d times, the new graph %d times; %d temporary files "
              "left behind by kills inside a save",
              kills, sawOld, sawNew, strays);
    }

    // Finding 6: kills inside a save leave ".NAME.tmp-PID-N" beside the file. The next save
    // removes those of processes that no longer exist and keeps those of running ones.
    void aSaveRemovesTheTemporariesOfKilledSavesOnly() {
        QTemporaryDir tmp;
        QVERIFY(tmp.isValid());
        const fs::path dir = tmp.path().toStdString();
        const fs::path file = dir / "graph.json";
        const pid_t dead = ::fork();
        QVERIFY(dead >= 0);
        if (dead == 0) ::_exit(0);
        int status = 0;
        QCOMPARE(::waitpid(dead, &status, 0), dead);  // reaped: the pid no longer exists
        const fs::path stale = dir / (".graph.json.tmp-" + std::to_string(dead) + "-0");
        const fs::path live = dir / (".graph.json.tmp-" + std::to_string(::getppid()) + "-3");
        const fs::path other = dir / (".other.json.tmp-" + std::to_string(dead) + "-0");
        for (const fs::path& p : {stale, live, other}) std::ofstream(p) << "{ half a gra";
        nodes::writeFileAtomically(file, "{}\n");
        QVERIFY2(!fs::exists(stale), "the temporary of a dead save was not removed");
        QVERIFY2(fs::exists(live), "the temporary of a running process was removed");
        QVERIFY2(fs::exists(other), "a temporary of another file was removed");
        QVERIFY(fs::exists(file));
    }

    // Saving through a symbolic link replaces the file it points at and keeps the link.
    void aSaveThroughASymbolicLinkKeepsTheLink() {
        QTemporaryDir tmp;
        QVERIFY(tmp.isValid());
        const fs::path dir = tmp.path().toStdString();
        fs::create_directories(dir / "real");
        const fs::path target = dir / "real" / "fire.json", link = dir / "fire.json";
        std::ofstream(target) << "{\"old\": 1}\n";
        fs::create_symlink(target, link);
        nodes::writeFileAtomically(link, "{\"new\": 2}\n");
        QVERIFY2(fs::is_symlink(fs::symlink_status(link)), "the link was replaced by a file");
        std::ifstream in(target);
        std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
        QCOMPARE(text, std::string("{\"new\": 2}\n"));
    }

    // A device is written in place: renaming over /dev/null would replace the device with a
    // regular file (for root). A FIFO stands in for the device, read by a child process.
    void aSaveToAPipeWritesIntoItAndKeepsIt() {
        QTemporaryDir tmp;
        QVERIFY(tmp.isValid());
        const fs::path fifo = fs::path(tmp.path().toStdString()) / "pipe.json";
        QVERIFY(::mkfifo(fifo.c_str(), 0600) == 0);
        int fds[2];
        QVERIFY(::pipe(fds) == 0);
        const pid_t reader = ::fork();
        QVERIFY(reader >= 0);
        if (reader == 0) {  // reads the FIFO to its end and passes the bytes on
            ::close(fds[0]);
            const int in = ::open(fifo.c_str(), O_RDONLY);
            char buf[256];
            ssize_t n;
            while (in >= 0 && (n = ::read(in, buf, sizeof buf)) > 0) (void)!::write(fds[1], buf, std::size_t(n));
            ::_exit(0);
        }
        ::close(fds[1]);
        nodes::writeFileAtomically(fifo, "{}\n");
        std::string got;
        char buf[256];
        ssize_t n;
        while ((n = ::read(fds[0], buf, sizeof buf)) > 0) got.append(buf, std::size_t(n));
        ::close(fds[0]);
        int status = 0;
        ::waitpid(reader, &status, 0);
        QCOMPARE(got, std::string("{}\n"));
        QVERIFY2(fs::is_fifo(fs::status(fifo)), "the pipe was replaced by a regular file");
    }
};

QTEST_GUILESS_MAIN(AtomicSaveTest)
#include "atomic_save_test.moc"
