import numpy as np, math
from eig import lattice
from eig4 import MAT
def op(na,nb,axis=True,form='volume',cross='full',Lsame=True,Nstrain=True):
    P,nbrs=lattice(na,nb); n=len(P)
    mat=['rock' if P[i][1]<nb/2 else 'water' for i in range(n)]
    rho=np.array([MAT[k][0] for k in mat]); Kb=np.array([MAT[k][1] for k in mat]); Gs=np.array([MAT[k][2] for k in mat])
    r=np.array([p[0] for p in P]) if axis else np.ones(n)
    rabs=lambda xr: abs(xr) if axis else 1.0
    A=np.ones(n); eta=2*math.pi*r*rho if axis else rho.copy(); m=eta*A
    N=np.array([sum((abs(xr)-P[i][0])*g[0] for j,gh,g,xr in nbrs[i]) for i in range(n)])
    def vel(u,j,gh):
        v=u[2*j:2*j+2].copy()
        if gh: v[0]=-v[0]
        return v
    def stresses(u):
        S=[]
        for i in range(n):
            ui=u[2*i:2*i+2]; L=np.zeros((2,2)); Lall=np.zeros((2,2))
            for j,gh,g,xr in nbrs[i]:
                w = A[j] if form=='volume' else m[j]/eta[i]
                d=-np.outer(ui-vel(u,j,gh),g)*w
                Lall+=d
                if not Lsame or mat[j]==mat[i]: L+=d
            tt=((N[i] if Nstrain else 1.0)*ui[0]/r[i]) if axis else 0.0
            vol=np.trace(Lall)+tt
            eps=np.zeros((3,3)); eps[:2,:2]=0.5*(L+L.T); eps[2,2]=tt
            S.append(2*Gs[i]*(eps-np.eye(3)*np.trace(eps)/3)+Kb[i]*vol*np.eye(3))
        return S
    def accel(u):
        S=stresses(u); a=np.zeros(2*n)
        for i in range(n):
            acc=np.zeros(2)
            for j,gh,g,xr in nbrs[i]:
                si=S[i][:2,:2].copy(); sj=S[j][:2,:2].copy()
                if gh: sj[0,1]=-sj[0,1]; sj[1,0]=-sj[1,0]
                if cross=='pressure' and mat[i]!=mat[j]:
                    si=np.eye(2)*np.trace(S[i])/3; sj=np.eye(2)*np.trace(S[j])/3
                if form=='volume':
                    acc+=A[j]*(r[i]*si+rabs(xr)*sj)@g/(rho[i]*r[i])
                else:
                    acc+=m[j]*(si/(rho[i]*eta[i])+sj/(rho[j]*eta[j]))@g
            if axis: acc[0]-=S[i][2,2]*N[i]/(rho[i]*r[i])
            a[2*i:2*i+2]=acc
        return a
    M=np.column_stack([accel(e) for e in np.eye(2*n)])
    lam=np.linalg.eigvals(M); om=np.sqrt(lam.astype(complex))
    ms=np.diag(np.repeat(m,2))@M
    # uniform pressure residual, real stress state sigma=-I everywhere
    res=0
    for i in range(n):
        acc=np.zeros(2)
        for j,gh,g,xr in nbrs[i]:
            if form=='volume': acc+=A[j]*(r[i]+rabs(xr))*(-g)/(rho[i]*r[i])
            else: acc+=m[j]*(-g)*(1/(rho[i]*eta[i])+1/(rho[j]*eta[j]))
        if axis: acc[0]+=N[i]/(rho[i]*r[i])
        if P[i][0]<na-3: res=max(res,np.abs(acc).max())
    return om.real.max(), np.abs(ms-ms.T).max()/np.abs(ms).max(), res
for kw,name in [(dict(axis=False,form='code'),"planar code form"),
                (dict(form='code'),"r-z code form"),
                (dict(form='code',Lsame=False),"r-z areal form, L^eta all nbrs, N hoop"),
                (dict(form='code',cross='pressure'),"r-z areal form, cross pairs p only, L^eta same"),
                (dict(form='volume',cross='pressure'),"r-z volume form, cross p only, L^A same"),
                (dict(form='volume',Lsame=False),"r-z volume form, L^A all nbrs")]:
    g,a,res=op(10,8,**kw); print(f"{name:48s} growth {g:.3f} asym {a:.1e} uniform-p residual {res:.2e}")
