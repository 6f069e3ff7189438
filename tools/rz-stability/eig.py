import numpy as np, math
from an import gradW, h, dx, sig, W
K,G=16.0,14.86; rho=1.0
def lattice(na,nb):
    P=[((a+0.5)*dx, b*dx) for a in range(na) for b in range(nb)]
    nbrs=[[] for _ in P]
    for i,(ri,zi) in enumerate(P):
        for j,(rj,zj) in enumerate(P):
            for ghost in (False,True):
                if ghost and rj>=2*h: continue
                xr=-rj if ghost else rj
                for sh in (-nb,0,nb):
                    d=(ri-xr, zi-(zj+sh*dx))
                    if d==(0.0,0.0): continue
                    g=gradW(d)
                    if g is None: continue
                    nbrs[i].append((j,ghost,g,xr))
    return P,nbrs
def operator(na,nb,variant):
    P,nbrs=lattice(na,nb); n=len(P)
    axis = variant!='planar'
    eta=np.array([2*math.pi*p[0]*rho if axis else rho for p in P]); m=eta*1.0  # A=1
    N=np.array([sum((abs(xr)-P[i][0])*g[0] for j,gh,g,xr in nbrs[i]) for i in range(n)])
    def vel(u,j,gh):
        v=u[2*j:2*j+2].copy()
        if gh: v[0]=-v[0]
        return v
    def stresses(u):
        S=[]
        for i in range(n):
            ui=u[2*i:2*i+2]; ri=P[i][0]
            Lm=np.zeros((2,2)); Le=np.zeros((2,2)); cont=0.0
            for j,gh,g,xr in nbrs[i]:
                uij=ui-vel(u,j,gh)
                Lm-=np.outer(uij,g)*(m[j]/eta[j])
                Le-=np.outer(uij,g)*(m[j]/eta[i])
                cont-= m[j]*np.dot(uij,g)/eta[i]
            hoop = ui[0]/ri if axis else 0.0
            if variant in ('planar','code','code_N1'):
                L=Lm; tt=hoop; vol=cont+hoop
            elif variant=='areal_cont':   # continuity from the area-weighted gradient
                L=Lm; tt=hoop; vol=np.trace(Lm)+hoop
            elif variant=='conjugate':    # strain work-conjugate to the pair force + N hoop
                L=Le; tt=N[i]*hoop; vol=np.trace(Le)+tt
            eps=np.zeros((3,3)); eps[:2,:2]=0.5*(L+L.T); eps[2,2]=tt
            dev=eps-np.eye(3)*np.trace(eps)/3
            p=-K*vol
            s=2*G*dev-p*np.eye(3)
            S.append(s)
        return S
    def accel(u):
        S=stresses(u); a=np.zeros(2*n)
        for i in range(n):
            si=S[i][:2,:2]/(rho*eta[i]); acc=np.zeros(2)
            for j,gh,g,xr in nbrs[i]:
                sj=S[j][:2,:2].copy()
                if gh: sj[0,1]=-sj[0,1]; sj[1,0]=-sj[1,0]
                acc+=m[j]*(si+sj/(rho*eta[j]))@g
            if axis:
                fac = 1.0 if variant=='code_N1' else N[i]
                acc[0]-=S[i][2,2]*fac/(rho*P[i][0])
            a[2*i:2*i+2]=acc
        return a
    M=np.column_stack([accel(e) for e in np.eye(2*n)])
    return P,M,m
if __name__=="__main__":
    import sys
    na,nb=10,6
    for v in ['planar','code','code_N1','areal_cont','conjugate']:
        P,M,m=operator(na,nb,v)
        lam,vec=np.linalg.eig(M)
        scale=np.abs(lam).max()
        k=np.argmax(lam.real)
        # growth rate sqrt(lambda) for omega^2=-lambda: unstable if lambda not real-negative
        om=np.sqrt(lam.astype(complex))
        g=om.real.max()
        kk=np.argmax(om.real)
        mode=np.abs(vec[:,kk]).reshape(-1,2).sum(1)
        rr=np.array([p[0] for p in P])
        rloc=(mode*rr).sum()/mode.sum()
        msym=np.diag(np.repeat(m,2))@M
        asym=np.abs(msym-msym.T).max()/np.abs(msym).max()
        print(f"{v:11s} max|Im lam|/max|lam|={np.abs(lam.imag).max()/scale:.3e} max Re lam/max|lam|={lam.real.max()/scale:+.3e} growth rate max Re sqrt(lam)={g:.3f} (c/dx units ~{math.sqrt((K+4*G/3)/rho):.2f}) fastest mode centred r={rloc:.2f}dx  asym(mass*M)={asym:.2e}")
