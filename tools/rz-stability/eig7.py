import numpy as np, math
import eig6
from an import sums
for a in range(3):
    s=sums((a+0.5))
    print(f"ring r={a+0.5}: N={s['N']:.3f}  stagnation div/k: code {0.5*s['Qrr']-s['Fzz']+0.5:+.3f}, areal+N {0.5*s['Qrr']-s['Fzz']+0.5*s['N']:+.3f}, volume+N {0.5*s['LArr']-s['LAzz']+0.5*s['N']:+.3f}, volume+1 {0.5*s['LArr']-s['LAzz']+0.5:+.3f}")
for kw,name in [(dict(form='volume',Lsame=False,Nstrain=False),"volume form, all nbrs, strain v_r/r, force N"),
                (dict(form='volume',cross='pressure',Nstrain=False),"volume form, cross p only, strain v_r/r, force N")]:
    g,a,res=eig6.op(10,8,**kw); print(f"{name:50s} growth {g:.3f} asym {a:.1e}")
