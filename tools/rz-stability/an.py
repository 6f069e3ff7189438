import numpy as np, math, sys
h=1.3; dx=1.0
sig=10/(7*math.pi*h*h)
def dW(q):
    if q<1: return q*(2.25*q-3.0)
    if q<2: t=2-q; return -0.75*t*t
    return 0.0
def W(q):
    if q<1: return 1-1.5*q*q+0.75*q**3
    if q<2: t=2-q; return 0.25*t**3
    return 0.0
def gradW(d):  # grad_i W for d = x_i - x_j
    dist=math.hypot(*d)
    if dist==0 or dist>=2*h: return None
    return np.array(d)/dist*sig*dW(dist/h)/h

def build(na,nb,axis=True):
    # particles (a,b); periodic z with period nb; ghosts across r=0 for r<2h
    P=[((a+0.5)*dx, b*dx) for a in range(na) for b in range(nb)]
    n=len(P)
    eta=[2*math.pi*p[0] if axis else 1.0 for p in P]
    nbrs=[[] for _ in range(n)]  # (j, ghost?, grad)
    for i,(ri,zi) in enumerate(P):
        for j,(rj,zj) in enumerate(P):
            for ghost in (False,True):
                if ghost and rj>=2*h: continue
                xr = -rj if ghost else rj
                for sh in (-nb,0,nb):
                    d=(ri-xr, zi-(zj+sh*dx))
                    if not ghost and j==i and sh==0: continue
                    g=gradW(d)
                    if g is None: continue
                    nbrs[i].append((j,ghost,g,xr))
    return P,eta,nbrs

def factors(na=8,nb=6):
    P,eta,nbrs=build(na,nb)
    out=[]
    for a in range(4):
        i=a*nb+2
        ri=P[i][0]
        N=sum(eta[j]/eta[j]*(abs(xr)-ri)*g[0] for j,gh,g,xr in nbrs[i])
        # continuity areal divergence for v=(r,0) and v=(0,z)
        def cont(vf):
            s=0
            for j,gh,g,xr in nbrs[i]:
                vi=np.array(vf(ri,0.0)); vj=np.array(vf(xr,0.0))
                s+= eta[j]*np.dot(vi-vj,g)  # m_j = eta_j*A, A=1
            return -s/eta[i]
        def contz():
            s=0
            for j,gh,g,xr in nbrs[i]:
                zj=P[i][1]-( P[i][1]-0) # placeholder
            return 0
        # z: v_z = z ; need z_j-z_i from gradient direction: use d
        sz=0; sLzz=0; sLrr=0; sr=0
        for j,gh,g,xr in nbrs[i]:
            # recover offset from g: offset = x_j - x_i = -(d); d direction parallel g. get via stored geometry
            pass
        out.append((a,ri,N))
    return out

# simpler: direct lattice sums with explicit offsets
def sums(ri, axis=True, corr=False):
    R=[]
    for ar in range(-6,7):
        for bz in range(-4,5):
            rj=ri+ar*dx; zj=bz*dx
            R.append((rj,zj))
    # real j: rj>0 ; ghost: image of real with r>0 at -r
    items=[]
    for (rj,zj) in R:
        if rj>0:
            items.append((rj,zj,False))
            if rj<2*h: items.append((-rj,zj,True))
    res={}
    N=0; Fzz=0; Qrr=0; Lrr=0; Lzz=0; etasum=0
    for (xr,zj,gh) in items:
        d=(ri-xr, 0-zj)
        if d==(0,0): etasum+= 2*math.pi*abs(xr)*sig*W(0); continue
        dist=math.hypot(*d)
        if dist<2*h: etasum+=2*math.pi*abs(xr)*sig*W(dist/h)
        g=gradW(d)
        if g is None: continue
        mj=2*math.pi*abs(xr) if axis else 1.0
        A=1.0
        N+=A*(abs(xr)-ri)*g[0]
        # v=(r,0): ghost position xr negative has v_r = xr (reflected velocity of -(-xr)) consistent linear
        Qrr+= -mj*((ri-xr)*g[0])/(2*math.pi*ri if axis else 1)
        Fzz+= -mj*((0-zj)*g[1])/(2*math.pi*ri if axis else 1)
        Lrr+= -A*((ri-xr)*g[0])
        Lzz+= -A*((0-zj)*g[1])
    return dict(r=ri,N=N,Qrr=Qrr,Fzz=Fzz,LArr=Lrr,LAzz=Lzz,eta_sum_over_eta=etasum/(2*math.pi*ri))

if __name__=="__main__":
    print("ring r/dx | N (code hoop factor) | cont. D_rr/k for v_r=kr | cont. D_zz/k for v_z=kz | L^A_rr | L^A_zz | sum m W/eta_i | stagnation div (v_r=r/2,v_z=-z): code, area-weighted")
    for a in range(6):
        s=sums((a+0.5)*dx)
        stag_code = 0.5*s['Qrr'] - s['Fzz'] + 0.5
        stag_A = 0.5*s['LArr'] - s['LAzz'] + 0.5
        print(f"{s['r']:.1f} | {s['N']:.3f} | {s['Qrr']:.3f} | {s['Fzz']:.3f} | {s['LArr']:.3f} | {s['LAzz']:.3f} | {s['eta_sum_over_eta']:.3f} | {stag_code:+.3f}, {stag_A:+.3f}")
