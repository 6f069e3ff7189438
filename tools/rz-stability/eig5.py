import numpy as np, math
from eig import lattice
from eig4 import MAT
def op(na,nb,ttN_force=True,layers=True,same_mat=False):
    P,nbrs=lattice(na,nb); n=len(P)
    mat=['rock' if (P[i][1]<nb/2 or not layers) else 'water' for i in range(n)]
    rho=np.array([MAT[k][0] for k in mat]); Kb=np.array([MAT[k][1] for k in mat]); Gs=np.array([MAT[k][2] for k in mat])
    r=np.array([p[0] for p in P]); A=np.ones(n); m=2*math.pi*r*rho*A
    N=np.array([sum((abs(xr)-P[i][0])*g[0] for j,gh,g,xr in nbrs[i]) for i in range(n)])
    Nh = N if ttN_force else np.ones(n)
    def vel(u,j,gh):
        v=u[2*j:2*j+2].copy()
        if gh: v[0]=-v[0]
        return v
    def stresses(u):
        S=[]
        for i in range(n):
            ui=u[2*i:2*i+2]; L=np.zeros((2,2)); Lall=np.zeros((2,2))
            for j,gh,g,xr in nbrs[i]:
                d=-np.outer(ui-vel(u,j,gh),g)*A[j]
                Lall+=d
                if not same_mat or mat[j]==mat[i]: L+=d
            tt=Nh[i]*ui[0]/r[i]; vol=np.trace(Lall)+tt
            eps=np.zeros((3,3)); eps[:2,:2]=0.5*(L+L.T); eps[2,2]=tt
            S.append(2*Gs[i]*(eps-np.eye(3)*np.trace(eps)/3)+Kb[i]*vol*np.eye(3))
        return S
    def accel(u):
        S=stresses(u); a=np.zeros(2*n)
        for i in range(n):
            acc=np.zeros(2)
            for j,gh,g,xr in nbrs[i]:
                sj=S[j][:2,:2].copy()
                if gh: sj[0,1]=-sj[0,1]; sj[1,0]=-sj[1,0]
                acc+=A[j]*(r[i]*S[i][:2,:2]+abs(xr)*sj)@g/(rho[i]*r[i])
            acc[0]-=S[i][2,2]*Nh[i]/(rho[i]*r[i])
            a[2*i:2*i+2]=acc
        return a
    M=np.column_stack([accel(e) for e in np.eye(2*n)])
    lam=np.linalg.eigvals(M); om=np.sqrt(lam.astype(complex))
    ms=np.diag(np.repeat(m,2))@M
    # static residual of a uniform pressure p=1 (sigma=-I) : pair + hoop
    res=0
    for i in range(n):
        acc=np.zeros(2)
        for j,gh,g,xr in nbrs[i]:
            acc+=A[j]*(r[i]+abs(xr))*(-np.eye(2))@g/(rho[i]*r[i])
        acc[0]-=(-1)*Nh[i]/(rho[i]*r[i])
        if P[i][0]<na-3: res=max(res,np.abs(acc).max())
    return om.real.max(), np.abs(ms-ms.T).max()/np.abs(ms).max(), res
for args,name in [((True,False),"volume form, one material, N hoop"),((True,True),"volume form, water/rock, N hoop"),((True,True,True),"volume form, water/rock, same-mat deviator"),((False,True),"volume form, water/rock, continuum 1/r")]:
    g,a,res=op(10,8,*args); print(f"{name:45s} growth {g:.3f} asym {a:.1e} uniform-p residual (interior) {res:.1e}")
