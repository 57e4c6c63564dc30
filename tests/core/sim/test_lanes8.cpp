// The eight-lane helpers the tracer and kill loops test and split particles with
// (pyrograph/core/lanes8.h) agree with the same operation written lane by lane.
//
// Law: load and store move exactly the 8 elements at any alignment; allOf(m) holds exactly when each of the 8 lanes of the comparison mask m is set, for
// every one of the 256 masks; splitXyz returns the x, y and z of 8 consecutive 3-float records
// and lengthSquaredXyz their squared lengths, bit for bit as lengthSquared computes them for
// one Vec3 (x^2 + y^2 + z^2, in that order); splitXyzw returns the four fields of 8 4-float
// records, each record's own, bit for bit.
#include <QtTest>

#include <cstring>
#include <random>

#include "pyrograph/core/lanes8.h"
#include "pyrograph/core/vec3.h"

using namespace pyro;

class Lanes8 : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void allOfHoldsOnlyWhenEveryLaneIsSet() {
        for (int bits = 0; bits < 256; ++bits) {
            float a[8], b[8];
            for (int l = 0; l < 8; ++l) {
                a[l] = float(l);
                b[l] = (bits >> l & 1) ? float(l) + 1.0f : float(l) - 1.0f;  // a < b exactly in the set lanes
            }
            const lanes8::I8 mask = lanes8::load(a) < lanes8::load(b);
            QCOMPARE(lanes8::allOf(mask), bits == 255);
        }
    }

    // load and store read and write 8 consecutive elements at any alignment: at every offset
    // of a float within a 32-byte line (clang compiled the earlier reference-returning view to
    // aligned loads, which fault at the odd offsets).
    void loadAndStoreWorkAtAnyAlignment() {
        alignas(32) float src[24], dst[24];
        alignas(32) int isrc[24], idst[24];
        for (int i = 0; i < 24; ++i) {
            src[i] = 0.5f * float(i);
            isrc[i] = 3 * i;
        }
        for (int off = 0; off < 8; ++off) {
            std::memset(dst, 0, sizeof dst);
            std::memset(idst, 0, sizeof idst);
            const lanes8::F8 v = lanes8::load(src + off);
            const lanes8::I8 w = lanes8::load(isrc + off);
            lanes8::store(dst + off, v + 1.0f);
            lanes8::store(idst + off, w + 1);
            for (int l = 0; l < 8; ++l) {
                QCOMPARE(v[l], src[off + l]);
                QCOMPARE(w[l], isrc[off + l]);
                QCOMPARE(dst[off + l], src[off + l] + 1.0f);
                QCOMPARE(idst[off + l], isrc[off + l] + 1);
            }
            for (int i = 0; i < 24; ++i)
                if (i < off || i >= off + 8) QVERIFY2(dst[i] == 0.0f && idst[i] == 0, "a store wrote outside its 8 elements");
        }
    }

    void splitXyzReturnsEachRecordsCoordinatesAndLengths() {
        std::mt19937 rng(3);
        std::uniform_real_distribution<float> u(-10.0f, 10.0f);
        Vec3 p[8];
        for (Vec3& v : p) v = {u(rng), u(rng), u(rng)};
        lanes8::F8 x, y, z, q;
        lanes8::splitXyz(&p[0].x, x, y, z);
        lanes8::lengthSquaredXyz(&p[0].x, q);
        for (int l = 0; l < 8; ++l) {
            QCOMPARE(x[l], p[l].x);
            QCOMPARE(y[l], p[l].y);
            QCOMPARE(z[l], p[l].z);
            const float want = lengthSquared(p[l]);
            const float got = q[l];
            QVERIFY(std::memcmp(&got, &want, sizeof got) == 0);
        }
    }

    void splitXyzwReturnsEachRecordsFourFields() {
        lanes8::F4 r[8];
        for (int l = 0; l < 8; ++l) r[l] = lanes8::F4{1.0f + float(l), 10.0f + float(l), 100.0f + float(l), 1000.0f + float(l)};
        lanes8::F8 a, b, c, d;
        lanes8::splitXyzw(r, a, b, c, d);
        for (int l = 0; l < 8; ++l) {
            QCOMPARE(a[l], r[l][0]);
            QCOMPARE(b[l], r[l][1]);
            QCOMPARE(c[l], r[l][2]);
            QCOMPARE(d[l], r[l][3]);
        }
    }
};

QTEST_APPLESS_MAIN(Lanes8)
#include "test_lanes8.moc"
