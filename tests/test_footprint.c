/* test_footprint.c — docs/math.md section 9 closed forms for section 1. */
#include <math.h>

#include "test.h"
#include "tmu_footprint.h"

#define DEGREES(r) ((r) * 180.0 / M_PI)

TEST(footprint_isotropic)
{
	struct tmu_footprint fp;
	tmu_footprint_from_jacobian(4, 0, 0, 4, &fp);
	CHECK_NEAR(fp.A, 16, 1e-12);
	CHECK_NEAR(fp.B, 0, 1e-12);
	CHECK_NEAR(fp.C, 16, 1e-12);
	CHECK_NEAR(fp.F, 256, 1e-12);
	CHECK_NEAR(fp.r_major, 4, 1e-12);
	CHECK_NEAR(fp.r_minor, 4, 1e-12);
	CHECK_NEAR(fp.theta, 0, 0);
	CHECK_NEAR(log2(fp.pmax), 2, 1e-12);
	/* Rotation invariance of the radii. */
	for (int deg = 0; deg < 360; deg += 15) {
		double a = deg * M_PI / 180, c = cos(a), s = sin(a);
		tmu_footprint_from_jacobian(4 * c, 4 * s, -4 * s, 4 * c, &fp);
		CHECK_NEAR(fp.r_major, 4, 1e-9);
		CHECK_NEAR(fp.r_minor, 4, 1e-9);
		CHECK_NEAR(fp.F, 256, 1e-9);
		CHECK_NEAR(fp.pmax, 4, 1e-9);
	}
}

TEST(footprint_u_major_and_transpose)
{
	struct tmu_footprint fp;
	tmu_footprint_from_jacobian(64, 0, 0, 1, &fp);
	CHECK_NEAR(fp.A, 1, 1e-12);
	CHECK_NEAR(fp.C, 4096, 1e-12);
	CHECK_NEAR(fp.F, 4096, 1e-9);
	CHECK_NEAR(fp.r_major, 64, 1e-9);
	CHECK_NEAR(fp.r_minor, 1, 1e-9);
	CHECK_NEAR(fabs(cos(fp.theta)), 1, 1e-12);   /* along u */
	CHECK_NEAR(fp.pmax, 64, 1e-12);
	CHECK_NEAR(fp.pmin, 1, 1e-12);
	/* The same footprint along v: theta 90 degrees. */
	tmu_footprint_from_jacobian(1, 0, 0, 64, &fp);
	CHECK_NEAR(DEGREES(fp.theta), 90, 1e-9);
	CHECK_NEAR(fp.r_major, 64, 1e-9);
	CHECK_NEAR(fp.r_minor, 1, 1e-9);
}

TEST(footprint_45_degrees_e32)
{
	struct tmu_footprint fp;
	double c = cos(M_PI / 4), s = sin(M_PI / 4);
	/* J = R45 * diag(32, 1): columns (ux, vx) and (uy, vy). */
	tmu_footprint_from_jacobian(32 * c, 32 * s, -s, c, &fp);
	CHECK_NEAR(fp.A, 512.5, 1e-9);
	CHECK_NEAR(fp.C, 512.5, 1e-9);
	CHECK_NEAR(fp.B, -1023, 1e-9);
	CHECK_NEAR(fp.F, 1024, 1e-9);
	CHECK_NEAR(DEGREES(fp.theta), 45, 1e-9);
	CHECK_NEAR(fp.r_major, 32, 1e-9);
	CHECK_NEAR(fp.r_minor, 1, 1e-9);
	CHECK_NEAR(fp.F, fp.A * fp.C - fp.B * fp.B / 4, 1e-6);
}

TEST(footprint_sheared)
{
	struct tmu_footprint fp;
	tmu_footprint_from_jacobian(8, 0, 8, 8, &fp);
	CHECK_NEAR(fp.px, 8, 1e-12);
	CHECK_NEAR(fp.py, sqrt(128), 1e-12);
	CHECK_NEAR(fp.py, 11.3137, 1e-4);
	CHECK_NEAR(fp.r_major, 12.944, 1e-3);
	CHECK_NEAR(fp.r_minor, 4.944, 1e-3);
	CHECK_NEAR(DEGREES(fp.theta), 31.72, 1e-2);
	/* singular values: product = |det J| = 64 */
	CHECK_NEAR(fp.r_major * fp.r_minor, 64, 1e-9);
}

TEST(footprint_degenerate_finite)
{
	struct tmu_footprint fp;
	tmu_footprint_from_jacobian(10, 0, 20, 0, &fp);   /* rank 1 */
	CHECK_NEAR(fp.F, 0, 0);
	CHECK_NEAR(fp.r_minor, 0, 1e-6);
	CHECK_NEAR(fp.r_major, sqrt(500), 1e-9);
	CHECK(isfinite(fp.theta));
	CHECK(!fp.bad);
	tmu_footprint_from_jacobian(0, 0, 0, 0, &fp);     /* magnification limit */
	CHECK(fp.r_major == 0 && fp.r_minor == 0 && fp.theta == 0 && fp.pmax == 0);
	tmu_footprint_from_jacobian(1e300, 0, 0, 1e300, &fp);   /* huge: clamped */
	CHECK(isfinite(fp.A) && isfinite(fp.F) && isfinite(fp.r_major));
	CHECK(!fp.bad);
	tmu_footprint_from_jacobian(NAN, 0, 0, 1, &fp);
	CHECK(fp.bad);
	CHECK(isfinite(fp.A) && isfinite(fp.r_major) && isfinite(fp.theta));
	tmu_footprint_from_jacobian(INFINITY, 0, 0, -INFINITY, &fp);
	CHECK(fp.bad);
	CHECK(isfinite(fp.pmax));
	/* derivs are scaled by the level-0 size */
	tmu_footprint_from_derivs(1.0 / 64, 0, 0, 1.0 / 128, 256, 512, &fp);
	CHECK_NEAR(fp.ux, 4, 1e-12);
	CHECK_NEAR(fp.vy, 4, 1e-12);
}
