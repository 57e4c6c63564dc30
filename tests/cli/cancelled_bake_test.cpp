// "a cancelled bake leaves only whole frames": whether the bake is cancelled between frames,
// in the middle of writing a frame, or the CLI is sent SIGTERM, the directory holds exactly
// the frames reported as written, each a complete file, and no temporary file.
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
