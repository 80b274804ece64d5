// prog.cpp - a C++ user of the installed libemaref (tests/install/api.sh
// builds it with  g++ prog.cpp $(pkg-config --cflags --libs emaref)):
// the paper case's parameters and derived quantities, one short run
// written as `emaref simulate` writes it, and the exact harmonics of a
// known signal through a C++ lambda.
//   prog OUT_DIR T_END   prints "f_b V", "k_n V", "samples N", "harm ok"
#include <emaref.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>

namespace {

// x(t) = 0.5 + 2 cos(2 pi f t + 0.3) + 0.25 cos(2 pi 3 f t - 1)
struct signal {
	double f;
};

int check_harmonics(double f)
{
	signal s = { f };
	ema_harm *h = nullptr;
	const int K = 2, pieces = 400;
	if (ema_harm_alloc(&h, 1, 3, f, 0.0, K, 0)) {
		std::fprintf(stderr, "ema_harm_alloc: %s\n", ema_error_message());
		return 1;
	}
	auto eval = [](void *ctx, double t, double *out) -> int {
		const double w = 2 * std::acos(-1.0) * static_cast<signal *>(ctx)->f;
		out[0] = 0.5 + 2 * std::cos(w * t + 0.3) + 0.25 * std::cos(3 * w * t - 1);
		return 0;
	};
	const double T = K / f;
	for (int i = 0; i < pieces; i++)
		if (ema_harm_add(h, T * i / pieces, T * (i + 1) / pieces, eval, &s)) {
			std::fprintf(stderr, "ema_harm_add: %s\n", ema_error_message());
			ema_harm_free(h);
			return 1;
		}
	int bad = ema_harm_check(h) != 0;
	const double want[4] = { 0.5, 2, 0, 0.25 }, phase[4] = { 0, 0.3, 0, -1 };
	for (int k = 0; k <= 3; k++) {
		double a, p;
		ema_harm_amplitude(h, 0, k, &a, &p);
		if (std::fabs(a - want[k]) > 1e-12 ||
		    (want[k] > 0 && k > 0 && std::fabs(p - phase[k]) > 1e-12)) {
			std::fprintf(stderr, "harmonic %d: %.17g (phase %.17g), want %.17g (%.17g)\n",
				     k, a, p, want[k], phase[k]);
			bad = 1;
		}
	}
	ema_harm_free(h);
	return bad;
}

} // namespace

int main(int argc, char **argv)
{
	if (argc != 3) {
		std::fprintf(stderr, "usage: prog OUT_DIR T_END\n");
		return 2;
	}
	ema_params p;
	ema_derived d;
	ema_params_default(&p);
	std::string tend = std::string("simulation.t_end=") + argv[2];
	if (ema_params_set(&p, tend.c_str(), "prog") || ema_params_derive(&p, &d)) {
		std::fprintf(stderr, "parameters: %s\n", ema_error_message());
		return 1;
	}
	std::printf("f_b %.17g\nk_n %.17g\n", d.f_b, d.k_n);

	// the run as `emaref simulate` does it: samples, exact harmonics, the
	// FFT results over [t_settle, t_end) with the rectangular window
	ema_case_opts o = {};
	o.keep_samples = 1;
	o.harmonics = 1;
	ema_case c;
	if (ema_case_run_derived(&p, &d, &o, &c)) {
		std::fprintf(stderr, "run: %s\n", c.message);
		ema_case_free(&c);
		return 1;
	}
	ema_fft_opts fo = { EMA_SPEC_RECT, 2.0, c.p.t_settle };
	ema_case_results r;
	ema_case_results_compute(&c, &fo, &r);
	int rc = ema_case_write_results(&c, &r, argv[1]);
	std::printf("samples %zu\n", c.ns);
	ema_case_free(&c);
	if (rc) {
		std::fprintf(stderr, "write: %s\n", ema_error_message());
		return 1;
	}
	if (check_harmonics(d.f_b))
		return 1;
	std::printf("harm ok\n");
	// a bad value is an error with a message naming the key
	if (ema_params_set(&p, "geometry.ball_diameter=-1", "prog") != EMA_ECONFIG ||
	    !std::strstr(ema_error_message(), "ball_diameter")) {
		std::fprintf(stderr, "no error for a negative ball diameter\n");
		return 1;
	}
	return 0;
}
