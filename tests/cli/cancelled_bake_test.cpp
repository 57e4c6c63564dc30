// "a cancelled bake leaves only whole frames": whether the bake is cancelled between frames,
// in the middle of writing a frame, or the CLI is sent SIGTERM, the directory holds exactly
// the frames reported as written, each a complete file, and no temporary file. A bake that
// would fill the disk stops before it does, keeping the frames it wrote.
#include <QtTest>

#include <csignal>
#include <fstream>

#include <sys/wait.h>

#include <sys/resource.h>


#include "cli_run.h"
#include "pyrograph/bake/vdb_bake.h"
#include "pyrograph/nodes/compile.h"
#include "pyrograph/nodes/preset.h"

using namespace clitest;
namespace fs = std::filesystem;

namespace {

pyro::nodes::CompiledScene campfire() {
    const auto g = pyro::nodes::loadPresetFile(sourceDir() / "presets" / "campfire.json");
    auto r = pyro::nodes::compile(g);
    if (!r.scene) throw std::runtime_error("campfire does not compile");
    return *r.scene;
}

std::vector<std::string> listDir(const fs::path& d) {
    std::vector<std::string> names;
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(d, ec)) names.push_back(e.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
}

std::string joined(const std::vector<std::string>& v) {
    std::string s;
    for (const auto& x : v) s += x + " ";
    return s;
}

}  // namespace

class CancelledBake : public QObject {
    Q_OBJECT
private Q_SLOTS:

    void aCancelledBakeLeavesOnlyWholeFrames_data() {
        QTest::addColumn<int>("cancelFrame");
        QTest::addColumn<int>("cancelCall");  // which callback call at that frame cancels
        QTest::newRow("between frames") << 4 << 1;
        QTest::newRow("while writing a frame") << 4 << 2;
        QTest::newRow("late in writing a frame") << 4 << 3;
    }
    void aCancelledBakeLeavesOnlyWholeFrames() {
        QFETCH(int, cancelFrame);
        QFETCH(int, cancelCall);
        QTemporaryDir tmp;
        QVERIFY(tmp.isValid());
        const fs::path dir = tmp.path().toStdString();
        pyro::bake::BakeSettings s;
        s.voxelSize = 0.04f;
        int calls = 0;
        const auto result = pyro::bake::bakeScene(campfire(), 2, 10, dir, s, [&](const pyro::bake::BakeProgress& p) {
            if (p.frame == cancelFrame) ++calls;
            return !(p.frame == cancelFrame && calls >= cancelCall);
        });
        QVERIFY(result.cancelled);
        // Frames 2 and 3 were finished before frame 4; frame 4 was never whole.
        QCOMPARE(result.frames, (std::vector<int>{2, 3}));
        const std::vector<std::string> expected{"campfire.0002.vdb", "campfire.0003.vdb"};
        QVERIFY2(listDir(dir) == expected, joined(listDir(dir)).c_str());
        for (const auto& f : expected) {
            const std::string e = pyro::bake::checkFrameFile(dir / f);
            QVERIFY2(e.empty(), e.c_str());
        }
    }

    // A write that fails part-way (here a file-size limit, as a full disk or a quota would)
    // is reported, and no cut-short frame is left under a frame's name: OpenVDB's writer does
    // not report its stream's failures, so the bake reads each frame's last grid back.
    void aBakeCutShortByAWriteFailureLeavesOnlyWholeFrames() {
        QTemporaryDir tmp;
        QVERIFY(tmp.isValid());
        const fs::path dir = tmp.path().toStdString();
        pyro::bake::BakeSettings s;
        s.voxelSize = 0.02f;
        // Measure a frame's size, then allow a little more than one frame (writes beyond the
        // limit fail with EFBIG once SIGXFSZ is ignored).
        (void)pyro::bake::bakeScene(campfire(), 3, 3, dir / "probe", s, {});
        const auto frameBytes = fs::file_size(dir / "probe" / "campfire.0003.vdb");
        QVERIFY(frameBytes > 4096);
        rlimit old{};
        QVERIFY(getrlimit(RLIMIT_FSIZE, &old) == 0);
        rlimit cap = old;
        cap.rlim_cur = rlim_t(frameBytes + frameBytes / 2);
        if (old.rlim_max != RLIM_INFINITY && cap.rlim_cur > old.rlim_max) QSKIP("a file size limit is already set");
        const auto oldHandler = std::signal(SIGXFSZ, SIG_IGN);
        QVERIFY(setrlimit(RLIMIT_FSIZE, &cap) == 0);
        std::string error;
        try {
            // A file per frame: each stays under the limit until the frames outgrow it.
            (void)pyro::bake::bakeScene(campfire(), 3, 60, dir / "bake", s, {});
        } catch (const pyro::bake::BakeError& e) {
            error = e.what();
        }
        setrlimit(RLIMIT_FSIZE, &old);
        std::signal(SIGXFSZ, oldHandler);
        QVERIFY2(!error.empty(), "no frame outgrew the limit: the test shows nothing");
        QVERIFY2(error.find("cut short") != std::string::npos, error.c_str());
        const auto names = listDir(dir / "bake");
        QVERIFY(!names.empty());
        for (const auto& f : names) {
            QVERIFY2(f.size() > 4 && f.substr(f.size() - 4) == ".vdb", ("a temporary file is left: " + f).c_str());
            const std::string e = pyro::bake::checkFrameFile(dir / "bake" / f);
            QVERIFY2(e.empty(), e.c_str());
        }
    }

    // The rule of BakeSettings::stopBeforeDiskFills, checked against frames whose sizes are
    // measured first: after frame j the bake goes on while (frames left) x (size of frame j)
    // fits in the free space, and stops at the first frame where it does not, with an error
    // that names the directory and the sizes, keeping the frames written whole. The progress
    // counts the bytes on disk: bytesWritten is the sum of the files' sizes, and projectedBytes
    // adds the frames left at the last frame's size.
    void aBakeThatWouldFillTheDiskStopsBeforeItDoes() {
        QTemporaryDir tmp;
        QVERIFY(tmp.isValid());
        const fs::path dir = tmp.path().toStdString();
        constexpr int first = 1, last = 8;
        pyro::bake::BakeSettings s;
        s.voxelSize = 0.04f;
        s.stopBeforeDiskFills = false;
        std::vector<pyro::bake::BakeProgress> seen;
        const auto reference = pyro::bake::bakeScene(campfire(), first, last, dir / "reference", s,
                                                     [&](const pyro::bake::BakeProgress& p) {
                                                         seen.push_back(p);
                                                         return true;
                                                     });
        std::vector<std::uintmax_t> size(last + 1, 0);
        std::uintmax_t sum = 0;
        for (int f = first; f <= last; ++f) {
            size[f] = fs::file_size(dir / "reference" / pyro::bake::frameFileName("campfire", f));
            sum += size[f];
        }
        QCOMPARE(reference.bytesWritten, sum);
        QCOMPARE(seen.back().bytesWritten, sum);
        QCOMPARE(seen.back().projectedBytes, sum);  // no frame left
        for (const auto& p : seen) {
            if (p.framesWritten == 0) continue;
            const int at = first + p.framesWritten - 1;  // the last frame written
            QCOMPARE(p.lastFrameBytes, size[at]);
            QCOMPARE(p.projectedBytes, p.bytesWritten + std::uintmax_t(last - at) * size[at]);
        }
        // Free space for what frame 1 says the rest needs, less one byte: the bake passes frame 1
        // only if it checks the rule exactly, and stops where the rule says (sizes differ per frame).
        const std::uintmax_t freeBytes = std::uintmax_t(last - first) * size[first] - 1;
        int stopAt = -1;
        for (int f = first; f < last && stopAt < 0; ++f)
            if (std::uintmax_t(last - f) * size[f] > freeBytes) stopAt = f;
        QVERIFY2(stopAt == first, "the chosen free space must stop the bake after its first frame");
        s.stopBeforeDiskFills = true;
        std::uintmax_t told = 0;
        s.freeBytes = [&](const fs::path& asked) {
            told = asked == dir / "guarded" ? freeBytes : 0;
            return told;
        };
        std::string error;
        try {
            (void)pyro::bake::bakeScene(campfire(), first, last, dir / "guarded", s, {});
        } catch (const pyro::bake::BakeError& e) {
            error = e.what();
        }
        QCOMPARE(told, freeBytes);
        QVERIFY2(error.find((dir / "guarded").string()) == 0, error.c_str());
        QVERIFY2(error.find("the disk would fill") != std::string::npos, error.c_str());
        QVERIFY2(error.find(std::to_string(last - stopAt) + " frames left") != std::string::npos, error.c_str());
        QVERIFY2(error.find(pyro::bake::byteSize(freeBytes) + " is free") != std::string::npos, error.c_str());
        std::vector<std::string> expected;
        for (int f = first; f <= stopAt; ++f) expected.push_back(pyro::bake::frameFileName("campfire", f));
        QVERIFY2(listDir(dir / "guarded") == expected, joined(listDir(dir / "guarded")).c_str());
        for (const auto& f : expected) QVERIFY(pyro::bake::checkFrameFile(dir / "guarded" / f).empty());
        // With room for the whole reference bake it stops only where the rule refuses a frame
        // (growing frames can project more than they take), and otherwise finishes.
        const std::uintmax_t roomy = sum;
        stopAt = -1;
        for (int f = first; f < last && stopAt < 0; ++f)
            if (std::uintmax_t(last - f) * size[f] > roomy) stopAt = f;
        s.freeBytes = [&](const fs::path&) { return roomy; };
        error.clear();
        pyro::bake::BakeResult r;
        try {
            r = pyro::bake::bakeScene(campfire(), first, last, dir / "roomy", s, {});
        } catch (const pyro::bake::BakeError& e) {
            error = e.what();
        }
        qInfo("with %s free the rule stops at frame %d (-1: never)", pyro::bake::byteSize(roomy).c_str(), stopAt);
        if (stopAt < 0) {
            QVERIFY2(error.empty(), error.c_str());
            QCOMPARE(int(r.frames.size()), last - first + 1);
        } else {
            QVERIFY2(!error.empty(), "the bake went on where the rule says stop");
            QCOMPARE(int(listDir(dir / "roomy").size()), stopAt - first + 1);
        }
    }

    // The memory guard (a frame's dense box beyond maxVoxelsPerFrame) names the frame's file.
    void aFrameTooBigForTheMemoryGuardIsNamed() {
        QTemporaryDir tmp;
        QVERIFY(tmp.isValid());
        pyro::bake::BakeSettings s;
        s.maxVoxelsPerFrame = 8;  // fewer than any frame of fire has
        std::string error;
        try {
            (void)pyro::bake::bakeScene(campfire(), 1, 2, fs::path(tmp.path().toStdString()), s, {});
        } catch (const pyro::bake::BakeError& e) {
            error = e.what();
        }
        QVERIFY2(error.find("campfire.0001.vdb: ") != std::string::npos, error.c_str());
        QVERIFY2(error.find("raise the voxel size") != std::string::npos, error.c_str());
    }

    void byteSizesReadAsPeopleWriteThem() {
        QCOMPARE(pyro::bake::byteSize(0), std::string("0 B"));
        QCOMPARE(pyro::bake::byteSize(999), std::string("999 B"));
        QCOMPARE(pyro::bake::byteSize(1000), std::string("1.00 kB"));
        QCOMPARE(pyro::bake::byteSize(1234567), std::string("1.23 MB"));
        QCOMPARE(pyro::bake::byteSize(98765432), std::string("98.8 MB"));
        QCOMPARE(pyro::bake::byteSize(999500000), std::string("1.00 GB"));
        QCOMPARE(pyro::bake::byteSize(1200000000000ull), std::string("1.20 TB"));
    }

    void aTerminatedCliBakeLeavesOnlyWholeFrames() {
        QTemporaryDir tmp;
        QVERIFY(tmp.isValid());
        const fs::path dir = fs::path(tmp.path().toStdString()) / "bake";
        QProcess p;
        p.start(cliPath(), {"bake", q(sourceDir() / "presets" / "campfire.json"), "--frames", "1-5000", "--out",
                            q(dir), "--voxel-size", "0.03"});
        QVERIFY(p.waitForStarted(30000));
        // Wait for two whole frames, then interrupt, whatever it is doing at that moment.
        bool two = false;
        for (int i = 0; i < 6000 && !two; ++i) {
            QTest::qWait(50);
            int n = 0;
            for (const auto& f : listDir(dir)) n += f.size() > 4 && f.substr(f.size() - 4) == ".vdb";
            two = n >= 2;
            if (p.state() == QProcess::NotRunning) break;
        }
        QVERIFY2(two, "the bake wrote fewer than two frames");
        p.terminate();
        if (!p.waitForFinished(120000)) {
            p.kill();
            p.waitForFinished();
            QFAIL("the bake did not stop after SIGTERM");
        }
        QCOMPARE(p.exitStatus(), QProcess::NormalExit);
        QCOMPARE(p.exitCode(), 130);
        const auto names = listDir(dir);
        QVERIFY(names.size() >= 2);
        for (std::size_t i = 0; i < names.size(); ++i) {
            char want[32];
            std::snprintf(want, sizeof want, "campfire.%04d.vdb", int(i) + 1);
            QVERIFY2(names[i] == want, ("unexpected file " + names[i] + " among " + joined(names)).c_str());
            const std::string e = pyro::bake::checkFrameFile(dir / names[i]);
            QVERIFY2(e.empty(), e.c_str());
        }
        QVERIFY2(QString::fromLocal8Bit(p.readAllStandardError()).contains("interrupted"), "no message");
    }

    // A SIGKILL inside a frame's write leaves its ".NAME.tmp-PID-N" temporary behind (nothing
    // can catch it). The next bake of the scene into the directory removes the temporaries of
    // processes that no longer exist, whichever frame they were for, and says so; a running
    // process's temporary and another scene's stay.
    void theNextBakeRemovesTheTemporariesOfKilledBakes() {
        QTemporaryDir tmp;
        QVERIFY(tmp.isValid());
        const fs::path dir = tmp.path().toStdString();
        const pid_t dead = ::fork();
        QVERIFY(dead >= 0);
        if (dead == 0) ::_exit(0);
        int status = 0;
        QCOMPARE(::waitpid(dead, &status, 0), dead);  // reaped: the pid no longer exists
        const std::string d = std::to_string(dead), live = std::to_string(::getpid());
        const std::vector<std::string> stale{".campfire.0002.vdb.tmp-" + d + "-0", ".campfire.0417.vdb.tmp-" + d + "-7"};
        const std::vector<std::string> kept{".campfire.0003.vdb.tmp-" + live + "-1", ".torch.0002.vdb.tmp-" + d + "-0",
                                            ".campfire.vdb.tmp-" + d + "-0", "campfire.0002.vdb.tmp-" + d + "-0"};
        for (const auto& n : stale) std::ofstream(dir / n) << "half a frame";
        for (const auto& n : kept) std::ofstream(dir / n) << "not ours to remove";
        const Run r = runCli({"bake", q(sourceDir() / "presets" / "campfire.json"), "--frames", "2-2", "--out", q(dir),
                              "--voxel-size", "0.05"});
        QVERIFY2(r.exitCode == 0, r.describe().c_str());
        QVERIFY2(r.err.find("removed 2 temporary files that an interrupted bake left") != std::string::npos, r.err.c_str());
        for (const auto& n : stale) QVERIFY2(!fs::exists(dir / n), ("a dead bake's temporary stayed: " + n).c_str());
        for (const auto& n : kept) QVERIFY2(fs::exists(dir / n), ("a temporary that is not a dead bake's was removed: " + n).c_str());
        QVERIFY(pyro::bake::checkFrameFile(dir / "campfire.0002.vdb").empty());
    }
};

QTEST_GUILESS_MAIN(CancelledBake)
#include "cancelled_bake_test.moc"
