# trace.csv -> per row: t, sigma_max(C), sigma_max(A), sigma_max(L) with L = A diag(1 - y^2) C (the paper's
# L = d psi / d x_t without the S term), speed
function smax(M,   T, v, w, i, j, k, it, n) {  # largest singular value of 3x3 M (power iteration on M^T M)
  for (i = 0; i < 3; i++) for (j = 0; j < 3; j++) { T[i,j] = 0; for (k = 0; k < 3; k++) T[i,j] += M[k,i] * M[k,j] }
  v[0] = 1; v[1] = 0.7; v[2] = 0.4
  for (it = 0; it < 60; it++) {
    for (i = 0; i < 3; i++) { w[i] = 0; for (j = 0; j < 3; j++) w[i] += T[i,j] * v[j] }
    n = sqrt(w[0]^2 + w[1]^2 + w[2]^2); if (n == 0) return 0
    for (i = 0; i < 3; i++) v[i] = w[i] / n
  }
  return sqrt(n)
}
BEGIN { FS = "," }
NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; next }
{
  for (i = 0; i < 3; i++) for (j = 0; j < 3; j++) { C[i,j] = $c["C_" i "_" j]; A[i,j] = $c["A_" i "_" j] }
  for (i = 0; i < 3; i++) { y = $c["y" i]; g[i] = 1 - y * y }
  for (i = 0; i < 3; i++) for (j = 0; j < 3; j++) { L[i,j] = 0; for (k = 0; k < 3; k++) L[i,j] += A[i,k] * g[k] * C[k,j] }
  printf "%8.1f %7.3f %7.3f %7.3f %7.3f\n", $c["t"], smax(C), smax(A), smax(L), $c["speed"]
}
