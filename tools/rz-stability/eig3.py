from eig2 import *
for na in (6,16):
    report(f"code na={na}",*operator2(na,6,('A',False,'eta',True)))
