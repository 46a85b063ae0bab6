// Interstitial Courant number: the fluid moves at phi/eps_f through the pores
scalar CoNum = 0;
{
    const scalarField sumPhi
    (
        fvc::surfaceSum(mag(phi)/fvc::interpolate(voidfraction))().primitiveField()
    );
    CoNum = 0.5*gMax(sumPhi/mesh.V().field())*runTime.deltaTValue();
}
