// Pressure with the superficial flux phi = eps_f U_f.S, so continuity reads
// d(eps)/dt + div(phi) = 0 (thesis Eq. 10); in MRF zones phi is relative and
// d(eps)/dt gains the frame's (Omega x r).grad(eps) (voidfractionFrameRate.H).
// rAUp weights grad p in U, Dp = eps rAUp in the pressure Laplacian.

volScalarField rAU(1.0/UEqn.A());
const surfaceScalarField voidfractionf("voidfractionf", fvc::interpolate(voidfraction));
volVectorField HbyA(constrainHbyA(rAU*UEqn.H(), U, p));
surfaceScalarField phiHbyA
(
    "phiHbyA",
    voidfractionf*fvc::flux(HbyA)
  + MRF.zeroFilter
    (
        fvc::interpolate(voidfraction*rAU)*fvc::ddtCorr(voidfraction, U, phi)
    )
);

MRF.makeRelative(voidfractionf, phiHbyA);

if (p.needReference())
{
    adjustPhi(phiHbyA, U, p);
}

const volScalarField rAUp("rAUp", rAU*pressureWeight);
const volScalarField Dp("Dp", rAUp*voidfraction);

if (pimple.nCorrPISO() <= 1)
{
    tUEqn.clear();
}

// Update the pressure BCs to ensure flux consistency
constrainPressure(p, voidfraction, U, phiHbyA, Dp, MRF);

while (pimple.correctNonOrthogonal())
{
    fvScalarMatrix pEqn
    (
        fvm::laplacian(Dp, p) == fvc::div(phiHbyA)
    );
    if (ddtVoidfraction)
    {
        pEqn -= fvc::ddt(voidfraction);
    }
    if (tFrameRate.valid())
    {
        // continuity in the rotating frame (voidfractionFrameRate.H)
        pEqn -= tFrameRate();
    }

    pEqn.setReference(pRefCell, pRefValue);

    // pFinal (converged to its tolerance) only on the last outer corrector's last
    // corrector: v1912's finalInnerIter() alone is true on every outer corrector, so
    // each of them would solve p to the final tolerance its next one overwrites
    pEqn.solve
    (
        mesh.solver(p.select(pimple.finalIter() && pimple.finalInnerIter()))
    );
    if (!monitor.checkFinite(p, runTime.value()))
    {
        break;
    }

    if (pimple.finalNonOrthogonalIter())
    {
        phi = phiHbyA - pEqn.flux();
    }
}

if (monitor.failed())
{
    // NaN pressure: leave U and phi as they are; the step is rolled back
    break;
}

#include "continuityErrs.H"

p.relax();

U = HbyA - rAUp*fvc::grad(p);
U.correctBoundaryConditions();
fvOptions.correct(U);
