// "a bake writes the five grids": `pyrograph-cli bake` writes one file per frame, named
// <preset name>.<frame, 4 digits>.vdb, each holding FloatGrids density, flame, fuel and
// temperature (fog volumes) and a Vec3SGrid vel, at the requested voxel size.
#include <QtTest>

#include <openvdb/openvdb.h>
#include <openvdb/io/File.h>

#include "cli_run.h"
#include "pyrograph/bake/vdb_bake.h"

using namespace clitest;
namespace fs = std::filesystem;

namespace {

struct FileCheck {
    std::string error;
    openvdb::Index64 scalarActive = 0;
};

// Opens `path` and checks its grids. Mass fractions are interpolated from values in [0, 1],
// so a trilinear resampling stays in [0, 1] (up to float rounding).
FileCheck checkFile(const fs::path& path, double voxelSize) {
    FileCheck c;
    openvdb::io::File file(path.string());
    try {
        file.open();
    } catch (const std::exception& e) {
        c.error = path.string() + ": cannot open: " + e.what();
        return c;
    }
    auto grids = file.getGrids();
    file.close();
    std::map<std::string, openvdb::GridBase::Ptr> byName;
    for (const auto& g : *grids) byName[g->getName()] = g;
    for (const char* name : {"density", "flame", "fuel", "temperature"}) {
        auto g = openvdb::gridPtrCast<openvdb::FloatGrid>(byName[name]);
        if (!g) {
            c.error = path.string() + ": no FloatGrid '" + name + "'";
            return c;
        }
        if (g->getGridClass() != openvdb::GRID_FOG_VOLUME) {
            c.error = path.string() + ": grid '" + name + "' is not a fog volume";
            return c;
        }
        if (std::abs(g->voxelSize()[0] - voxelSize) > 1e-6 * voxelSize) {
            c.error = path.string() + ": grid '" + name + "' has voxel size " + std::to_string(g->voxelSize()[0]);
            return c;
        }
        c.scalarActive += g->activeVoxelCount();
        if (std::string(name) != "temperature" && g->activeVoxelCount() > 0) {
            float lo = 1e30f, hi = -1e30f;
            for (auto it = g->cbeginValueOn(); it; ++it) {
                lo = std::min(lo, *it);
                hi = std::max(hi, *it);
            }
            if (lo < -1e-5f || hi > 1.0f + 1e-5f) {
                c.error = path.string() + ": '" + name + "' mass fraction outside [0,1]: " + std::to_string(lo) +
                          ".." + std::to_string(hi);
                return c;
            }
        }
    }
    auto vel = openvdb::gridPtrCast<openvdb::Vec3SGrid>(byName["vel"]);
    if (!vel) {
        c.error = path.string() + ": no Vec3SGrid 'vel'";
        return c;
    }
    if (vel->getVectorType() != openvdb::VEC_CONTRAVARIANT_RELATIVE) c.error = path.string() + ": vel vector type";
    if (grids->size() != 5) c.error = path.string() + ": " + std::to_string(grids->size()) + " grids, expected 5";
    return c;
}

}  // namespace

class BakeGrids : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void initTestCase() { openvdb::initialize(); }

    void aBakeWritesTheFiveGrids_data() {
        QTest::addColumn<QString>("preset");
        QTest::addColumn<QString>("name");
        QTest::addColumn<bool>("half");
        QTest::newRow("campfire") << "campfire.json" << "campfire" << false;
        QTest::newRow("campfire half") << "campfire.json" << "campfire" << true;
        QTest::newRow("seed-ball") << "seed-ball.json" << "seed-ball" << false;
    }
    void aBakeWritesTheFiveGrids() {
        QFETCH(QString, preset);
        QFETCH(QString, name);
        QFETCH(bool, half);
        const fs::path file = sourceDir() / "presets" / preset.toStdString();
        QVERIFY2(fs::exists(file), ("missing " + file.string()).c_str());
        QTemporaryDir tmp;
        QVERIFY(tmp.isValid());
        const fs::path out = fs::path(tmp.path().toStdString()) / "bake";
        const double voxel = 0.08;
        QStringList args{"bake", q(file), "--frames", "28-30", "--out", q(out), "--voxel-size", "0.08"};
        if (half) args << "--half";
        const Run r = runCli(args);
        QVERIFY2(r.ok(), r.describe().c_str());

        std::vector<std::string> names;
        for (const auto& e : fs::directory_iterator(out)) names.push_back(e.path().filename().string());
        std::sort(names.begin(), names.end());
        const std::string n = name.toStdString();
        const std::vector<std::string> expected{n + ".0028.vdb", n + ".0029.vdb", n + ".0030.vdb"};
        QVERIFY2(names == expected, ("files: " + [&] { std::string s; for (auto& x : names) s += x + " "; return s; }()).c_str());

        openvdb::Index64 active = 0;
        for (const auto& f : expected) {
            const FileCheck c = checkFile(out / f, voxel);
            QVERIFY2(c.error.empty(), c.error.c_str());
            active += c.scalarActive;
        }
        // A burning or smoking scene half a second in has something to show.
        QVERIFY2(active > 0, "every scalar grid is empty");

        // vdb_print (libopenvdb-tools), the tool artists use to inspect a file, lists them.
        const QString vdbPrint = QStandardPaths::findExecutable("vdb_print");
        if (!vdbPrint.isEmpty()) {
            QProcess p;
            p.start(vdbPrint, {q(out / expected.front())});
            QVERIFY(p.waitForFinished(60000));
            QCOMPARE(p.exitCode(), 0);
            const QString listing = QString::fromLocal8Bit(p.readAllStandardOutput());
            for (const char* g : {"density", "flame", "fuel", "temperature", "vel"})
                QVERIFY2(listing.contains(QString(g) + " "), qPrintable("vdb_print does not list " + QString(g) + ":\n" + listing));
        }
    }

    // Frame file names stay under the file system's 255 bytes whatever the scene is called,
    // and keep the characters a shell and every DCC tool accept.
    void frameFileNamesAreShortAndPlain() {
        QCOMPARE(pyro::bake::frameFileName("camp fire/2", 7), std::string("camp_fire_2.0007.vdb"));
        QCOMPARE(pyro::bake::frameFileName("", 12), std::string("bake.0012.vdb"));
        const std::string longName = pyro::bake::frameFileName(std::string(300, 'n'), 1);
        QCOMPARE(longName, std::string(pyro::bake::kMaxFileStemLength, 'n') + ".0001.vdb");
        QVERIFY(longName.size() + 24 <= 255);  // with the writer's ".", ".tmp-PID-N"
    }

    void halfPrecisionMakesSmallerFiles() {
        const fs::path file = sourceDir() / "presets" / "campfire.json";
        QTemporaryDir tmp;
        QVERIFY(tmp.isValid());
        const fs::path d = tmp.path().toStdString();
        for (const char* mode : {"--full", "--half"}) {
            const Run r = runCli({"bake", q(file), "--frames", "30", "--out", q(d / mode), "--voxel-size", "0.05",
                                  "--no-compress", mode});
            QVERIFY2(r.ok(), r.describe().c_str());
        }
        const auto full = fs::file_size(d / "--full" / "campfire.0030.vdb");
        const auto half = fs::file_size(d / "--half" / "campfire.0030.vdb");
        QVERIFY2(half < full, (std::to_string(half) + " >= " + std::to_string(full)).c_str());
    }
};

QTEST_GUILESS_MAIN(BakeGrids)
#include "bake_grids_test.moc"
