// jointdyn/core/polynomial.hpp: real polynomials in descending powers (MATLAB order) and
// the root finding the exact margins rest on.
#pragma once
#include <complex>
#include <vector>

namespace jointdyn {

//! Coefficients in descending powers of the variable: {a_n, ..., a_1, a_0}.
using Poly = std::vector<double>;

//! Degree after dropping leading zeros; -1 for the zero polynomial.
int degree(const Poly& p);
//! Drop leading (highest-power) zero coefficients; the zero polynomial becomes {0}.
Poly trim(const Poly& p);
double evaluate(const Poly& p, double x);
std::complex<double> evaluate(const Poly& p, std::complex<double> x);
Poly multiply(const Poly& a, const Poly& b);
Poly add(const Poly& a, const Poly& b);
Poly scale(const Poly& a, double k);
Poly derivative(const Poly& p);
//! As multiply, add and scale (the same arithmetic, in the same order), into *out, whose storage
//! is reused: no allocation once it has grown. out must not alias an argument.
void multiply_into(const Poly& a, const Poly& b, Poly* out);
void add_into(const Poly& a, const Poly& b, Poly* out);
void scale_into(const Poly& a, double k, Poly* out);

//! Even and odd parts on the imaginary axis: p(j w) = E(w^2) + j w O(w^2).
//! Returns {E, O} as polynomials in x = w^2.
struct ImagAxisParts {
  Poly even;  //!< Re p(jw) as a polynomial in x = w^2
  Poly odd;   //!< Im p(jw) / w as a polynomial in x = w^2
};
ImagAxisParts imag_axis_parts(const Poly& p);
//! As imag_axis_parts, into *out (its storage reused).
void imag_axis_parts_into(const Poly& p, ImagAxisParts* out);

//! All distinct real roots of p in the open interval (lo, hi), ascending.
//! Method: the real roots of p' split the line into monotone pieces; each piece holding a
//! sign change is solved by safeguarded Newton/bisection to full double precision.
//! Recursion ends at degree 2 (closed form). Roots of even multiplicity are found where
//! a derivative root is itself a root (|p| <= 8 eps * sum |a_i x^i|).
std::vector<double> real_roots(const Poly& p, double lo, double hi);
//! All distinct real roots on the whole line.
std::vector<double> real_roots(const Poly& p);

//! All complex roots (companion-matrix eigenvalues). Leading zeros are dropped first.
std::vector<std::complex<double>> roots(const Poly& p);

//! Routh-Hurwitz: true when every root of p has a strictly negative real part.
//! A zero in the first column (a root on or across the imaginary axis) gives false.
bool is_hurwitz(const Poly& p);

}  // namespace jointdyn
