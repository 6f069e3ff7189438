import numpy as np, math
from eig import lattice, gradW, dx
MAT={'rock':(2.44,16.0,14.86),'water':(1.0,2.2,0.0)}
def op(na,nb,axis,Lform,ttN,same_mat,forceN=True,layers=True):
    P,nbrs=lattice(na,nb); n=len(P)
    mat=['rock' if (P[i][1]<nb/2 or not layers) else 'water' for i in range(n)]
    rho=np.array([MAT[k][0] for k in mat]); Kb=np.array([MAT[k][1] for k in mat]); Gs=np.array([MAT[k][2] for k in mat])
    eta=np.array([(2*math.pi*P[i][0] if axis else 1.0)*rho[i] for i in range(n)]); m=eta.copy()
    N=np.array([sum((abs(xr)-P[i][0])*g[0] for j,gh,g,xr in nbrs[i]) for i in range(n)]) if axis else np.zeros(n)
    def vel(u,j,gh):
        v=u[2*j:2*j+2].copy()
        if gh: v[0]=-v[0]
        return v
    def stresses(u):
        S=[]
        for i in range(n):
            ui=u[2*i:2*i+2]; ri=P[i][0]
            L=np.zeros((2,2)); cont=0.0
            for j,gh,g,xr in nbrs[i]:
                uij=ui-vel(u,j,gh)
                cont-=m[j]*np.dot(uij,g)/eta[i]
                if same_mat and mat[j]!=mat[i]: continue
                w = m[j]/eta[j] if Lform=='A' else m[j]/eta[i]
                L-=np.outer(uij,g)*w
            tt=((N[i] if ttN else 1.0)*ui[0]/ri) if axis else 0.0
            vol=cont+tt
            eps=np.zeros((3,3)); eps[:2,:2]=0.5*(L+L.T); eps[2,2]=tt
            dev=eps-np.eye(3)*np.trace(eps)/3
            S.append(2*Gs[i]*dev+Kb[i]*vol*np.eye(3))
        return S
    def accel(u):
        S=stresses(u); a=np.zeros(2*n)
        for i in range(n):
            si=S[i][:2,:2]/(rho[i]*eta[i]); acc=np.zeros(2)
            for j,gh,g,xr in nbrs[i]:
                sj=S[j][:2,:2].copy()
                if gh: sj[0,1]=-sj[0,1]; sj[1,0]=-sj[1,0]
                acc+=m[j]*(si+sj/(rho[j]*eta[j]))@g
            if axis: acc[0]-=S[i][2,2]*(N[i] if forceN else 1.0)/(rho[i]*P[i][0])
            a[2*i:2*i+2]=acc
        return a
    M=np.column_stack([accel(e) for e in np.eye(2*n)])
    lam,vec=np.linalg.eig(M); om=np.sqrt(lam.astype(complex)); kk=np.argmax(om.real)
    mode=np.abs(vec[:,kk]).reshape(-1,2); amp=np.sqrt((mode**2).sum(1)).reshape(na,nb).max(1); amp/=amp.max()
    ms=np.diag(np.repeat(m,2))@M
    return om.real[kk], np.abs(ms-ms.T).max()/np.abs(ms).max(), amp
na,nb=10,8
for name,args in [("planar, code (L^A same-material)",(False,'A',False,True)),
                  ("r-z, code (L^A same-mat, v_r/r)",(True,'A',False,True)),
                  ("r-z, L^eta same-mat, N v_r/r",(True,'eta',True,True)),
                  ("r-z, L^eta all neighbours, N v_r/r",(True,'eta',True,False)),
                  ("planar, L^rho all neighbours",(False,'eta',False,False))]:
    g,a,amp=op(na,nb,*args)
    print(f"{name:40s} growth {g:.3f} asym {a:.1e} ring amp {np.round(amp[:5],2)}")
