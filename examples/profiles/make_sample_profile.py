#!/usr/bin/python3
# Writes sample-jenkins-e1-ratio2.csv (a synthetic profile for the README example) with scipy.
# Kept as the provenance of that file; knudsen itself does not need scipy.
import numpy as np
from scipy.integrate import solve_bvp
from math import pi, sqrt
d = 1/35; nubar = 0.05; TH = 2.0
def g0(n): return (2-n)/(2*(1-n)**3)
def dg0(n): return (5-2*n)/(2*(1-n)**4)
def K(n,T): return 75/64/(d*d*sqrt(pi))*np.sqrt(T)*(1/g0(n)+24/5*n+144/25*(1+32/(9*pi))*n*n*g0(n))
def p(n): return 6*n/(pi*d**3)*(1+4*n*g0(n))
def dp(n): return 6/(pi*d**3)*(1+8*n*g0(n)+4*n*n*dg0(n))
def f(x,y):
    T,n,q,c = y
    Tp = -q/K(n,T)
    npr = -(p(n)/T)/dp(n)*Tp * T / T  # P = T p(n): dP = p dT + T p' dn = 0 -> dn = -p/(T p') dT
    npr = -p(n)/(T*dp(n))*Tp
    return np.vstack([Tp, npr, 0*q, n])
def bc(a,b): return np.array([a[0]-1, b[0]-TH, a[3], b[3]-nubar])
x = np.linspace(0,1,50)
y = np.vstack([1+x, nubar*np.ones_like(x), -1000*np.ones_like(x), nubar*x])
s = solve_bvp(f, bc, x, y, tol=1e-8, max_nodes=100000)
print(s.status, s.message)
dx = 1/30
xs = (np.arange(1,29)+0.5)*dx
Y = s.sol(xs)
with open(__import__('os').path.join(__import__('os').path.dirname(__file__), 'sample-jenkins-e1-ratio2.csv'), 'w') as fo:
    fo.write("# Synthetic profile: Jenkins (1998) BVP solution at e = 1, nu_bar = 0.05, T_H/T_C = 2, L/d = 35,\n")
    fo.write("# sampled at the centres of the 28 interior strips of 30 (wall-adjacent strips dropped, as the paper does).\n")
    fo.write("# Made with scipy.integrate.solve_bvp (tol 1e-8) before knudsen's own BVP solver existed; q is that solution's q.\n")
    fo.write("# Units: m = 1, x in units of L, T in units of T_C.\n")
    fo.write("x,nu,T,q\n")
    for i in range(len(xs)):
        fo.write(f"{xs[i]:.10g},{Y[1,i]:.10g},{Y[0,i]:.10g},{Y[2,i]:.10g}\n")
