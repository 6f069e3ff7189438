import numpy as np, math
import eig
from eig import *
# extra variants by monkeypatching the stresses choice
def operator2(na,nb,variant):
    P,nbrs=lattice(na,nb); n=len(P)
    eta=np.array([2*math.pi*p[0]*rho for p in P]); m=eta.copy()
    N=np.array([sum((abs(xr)-P[i][0])*g[0] for j,gh,g,xr in nbrs[i]) for i in range(n)])
    Lstr,ttN,volform,forceN = variant
    def vel(u,j,gh):
        v=u[2*j:2*j+2].copy()
        if gh: v[0]=-v[0]
        return v
    def stresses(u):
        S=[]
        for i in range(n):
            ui=u[2*i:2*i+2]; ri=P[i][0]
            Lm=np.zeros((2,2)); Le=np.zeros((2,2))
            for j,gh,g,xr in nbrs[i]:
                uij=ui-vel(u,j,gh)
                Lm-=np.outer(uij,g)*(m[j]/eta[j]); Le-=np.outer(uij,g)*(m[j]/eta[i])
            L = Lm if Lstr=='A' else Le
            tt=(N[i] if ttN else 1.0)*ui[0]/ri
            vol=(np.trace(Le) if volform=='eta' else np.trace(Lm)) + tt
            eps=np.zeros((3,3)); eps[:2,:2]=0.5*(L+L.T); eps[2,2]=tt
            dev=eps-np.eye(3)*np.trace(eps)/3
            S.append(2*G*dev+K*vol*np.eye(3))
        return S
    def accel(u):
        S=stresses(u); a=np.zeros(2*n)
        for i in range(n):
            si=S[i][:2,:2]/(rho*eta[i]); acc=np.zeros(2)
            for j,gh,g,xr in nbrs[i]:
                sj=S[j][:2,:2].copy()
                if gh: sj[0,1]=-sj[0,1]; sj[1,0]=-sj[1,0]
                acc+=m[j]*(si+sj/(rho*eta[j]))@g
            acc[0]-=S[i][2,2]*(N[i] if forceN else 1.0)/(rho*P[i][0])
            a[2*i:2*i+2]=acc
        return a
    M=np.column_stack([accel(e) for e in np.eye(2*n)])
    return P,M,m,nb
def report(name,P,M,m,nb):
    lam,vec=np.linalg.eig(M)
    om=np.sqrt(lam.astype(complex)); kk=np.argmax(om.real); g=om.real[kk]
    mode=np.abs(vec[:,kk]).reshape(-1,2); amp=np.sqrt((mode**2).sum(1)).reshape(-1,nb).max(1)
    amp/=amp.max()
    msym=np.diag(np.repeat(m,2))@M
    print(f"{name:42s} growth {g:.3f}  asym {np.abs(msym-msym.T).max()/np.abs(msym).max():.1e}  mode amp by ring {np.round(amp[:6],2)}")
for name,v in [("code (L^A, tt=v_r/r, vol=trL^eta+v_r/r, force N)",('A',False,'eta',True)),
               ("continuity hoop N only",('A',False,'eta',True)),
               ("deviator L^eta only",('eta',False,'eta',True)),
               ("D_tt=N v_r/r only (both)",('A',True,'eta',True)),
               ("conjugate: L^eta, N v_r/r, force N",('eta',True,'eta',True)),
               ("conjugate N=1: L^eta, v_r/r, force 1/r",('eta',False,'eta',False))]:
    report(name,*operator2(10,6,v))
