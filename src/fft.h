/* The in-place radix-2 fast Fourier transform (fft.c). */
#ifndef FERRO_FFT_H
#define FERRO_FFT_H

// in place, unnormalised: X_k = sum_j x_j exp(sign 2 pi i j k / n) of re + i im, n a power of 2;
// tw: the table of fe_fftTable for n (NULL: the twiddle factors computed as it goes)
void fe_fft(double *re, double *im, long n, int sign, const double *tw);
void fe_fftTable(double *tw, long n);   // cos(2 pi k / n), -sin(2 pi k / n), k < n/2 (n doubles)

#endif
